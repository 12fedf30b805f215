// `pumatune report`: the paper's figures for one stored job, as images, gnuplot scripts, data
// files and an index.html in one directory (client/report/*: the MRAC figures in mrac_report.h,
// the path figures in path_report.h, the page in html.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/report/html.h"
#include "client/rpc/coordinator_client.h"

namespace pumatune::cli::report {

struct ReportOptions {
  int64_t job_id = 0;
  std::string dir;               // created if missing
  bool local = false;            // re-simulate in process rather than with TraceGenome
  std::vector<uint32_t> points;  // of a path job's Fig. 20; empty: the first and the last
  // More MRAC jobs: a comparison of job_id with these (comparison.h), at most kMaxCompared in all.
  std::vector<int64_t> compare;
};

// Writes the report; returns the names of the files written in `dir`, index.html last.
// INVALID_ARGUMENT (exit code 2): `dir` cannot be created or written in, no such job, a job of
// a kind without figures (benchmark), --points outside the path, more than kMaxCompared jobs or
// a job compared that is not an MRAC tuning job; FAILED_PRECONDITION: gnuplot is
// missing, or the job has no committed generation yet; otherwise the coordinator's errors.
absl::StatusOr<std::vector<std::string>> WriteReport(const CoordinatorClient& client,
                                                     const ReportOptions& options);

// Writes each plot's gnuplot script to `dir` and runs `gnuplot` on it, then writes index.html;
// the .dat files the plots read must be there already. Returns the names of the files written,
// index.html last.
absl::StatusOr<std::vector<std::string>> WritePage(const Page& page, const std::string& dir,
                                                   const std::string& gnuplot);

}  // namespace pumatune::cli::report
