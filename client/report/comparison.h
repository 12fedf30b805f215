// `pumatune report JOB1 JOB2 ... -o DIR` (issue 16): up to kMaxCompared MRAC tuning jobs side by
// side, each labelled "job N (name)": their best fitness per generation, and their best gains
// re-simulated on the paper's step, sinusoid and disturbance scenarios (the norm of the tracking
// error ε = θd − q over the six joints), with a table of J per scenario.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/report/html.h"
#include "client/rpc/connection.h"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli::report {

inline constexpr size_t kMaxCompared = 4;

// One job to compare, as the coordinator returned it.
struct ComparedJob {
  v1::Job job;
  v1::GetBestResponse best;
  v1::GetGenerationsResponse generations;
};

// Writes the comparison's .dat files to `dir` and fills `page` with its sections and tables.
// Every job is an MRAC tuning job (the caller checks); FAILED_PRECONDITION for one whose best
// genome is not one of its gains. The re-simulations run in process.
absl::Status AddComparison(const std::vector<ComparedJob>& jobs, const std::string& dir,
                           Page& page);

}  // namespace pumatune::cli::report
