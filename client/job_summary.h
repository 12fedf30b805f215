// Short human-readable descriptions of a job for `pumatune jobs` and `pumatune show`.
#pragma once

#include <google/protobuf/timestamp.pb.h>

#include <string>

#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// "2026-12-12 16:50:04" (UTC), or "-" for an unset time.
std::string FormatTimestamp(const google::protobuf::Timestamp& t);

// "6/20", or "-/20" before the first committed generation.
std::string GenerationProgress(const v1::Job& job);

// The best fitness, or "-" before the first committed generation.
std::string BestFitness(const v1::Job& job);

// "MRAC tuning: puma560-akb, diagonal, scenarios step (weight 1, unlimited)", or
// "benchmark: rastrigin, 10 genes in [-5.12, 5.12]".
std::string ProblemSummary(const v1::JobSpec& spec);

// "4 islands × 70, 10 elites, crossover 0.8, gaussian mutation, migration forward 0.2 every 5",
// with the proto's defaults filled in.
std::string GaSummary(const v1::GaOptions& ga);

// "20 generations, stall 50, tolerance 1e-06", with the proto's defaults filled in.
std::string StoppingSummary(const v1::Stopping& stopping);

}  // namespace pumatune::cli
