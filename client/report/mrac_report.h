// The report of an MRAC tuning job (paper §V): its best gains re-simulated on the job's own
// scenarios and on the paper's step (unlimited and Table 4 actuators), sinusoid and disturbance
// scenarios; the figures, tables and .dat files of Figs. 4–19.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/report/mrac_figures.h"
#include "client/report/section.h"
#include "client/rpc/coordinator_client.h"
#include "pumatune/v1/coordinator.pb.h"

namespace pumatune::cli::report {

struct MracJob {
  v1::Job job;
  v1::GetBestResponse best;
  v1::GetGenerationsResponse generations;
};

struct MracReport {
  std::vector<Section> sections;
  std::vector<Table> tables;  // the runs, and the diagnostics per joint and run
  std::string tuned_on;       // the job's scenarios, for the page's summary
};

// Re-simulates (on the coordinator unless `local`; see resimulation.h) and writes every run's
// .dat and Fig. 4's .dat to `dir`. INVALID_ARGUMENT if the job's spec cannot be simulated;
// FAILED_PRECONDITION if the best genome is not one of its MRAC gains.
absl::StatusOr<MracReport> WriteMracData(const CoordinatorClient& client, const MracJob& job,
                                         bool local, const std::string& dir);

}  // namespace pumatune::cli::report
