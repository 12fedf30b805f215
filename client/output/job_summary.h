// Short human-readable descriptions of a job for `pumatune jobs` and `pumatune show`. They print
// what the spec says: the coordinator stores specs with their defaults filled in, and a spec that
// has not been through it is to be filled first (problems::FillDefaults,
// worker/problems/spec_defaults.h).
#pragma once

#include <google/protobuf/timestamp.pb.h>

#include <string>

#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// "2026-12-12 16:50:04" (UTC), or "-" for an unset time.
std::string FormatTimestamp(const google::protobuf::Timestamp& t);

// "6/20", or "-/20" before the first committed generation, "20/20 + polish 3" in the hybrid
// polish after 20 generations ("14/20 + polish 3" when max evaluations ended the islands at 14);
// for a path job the points planned, "12/148 points".
std::string GenerationProgress(const v1::Job& job);

// The best fitness as FormatFitness gives it ("infeasible, violation 0.31" for an MRAC tuning
// job's infeasible best), or "-" before the first committed generation; for a path job the
// largest waypoint error so far, "max error 0.41 mm", or "-" before the first point.
std::string BestFitness(const v1::Job& job);

// A job's verification: verified or not, J at the tighter tolerances, the difference.
std::string VerificationSummary(const v1::Verification& v);

// "MRAC tuning: puma560-akb, diagonal, scenarios step (weight 1, unlimited)", or
// "benchmark: rastrigin, 10 genes in [-5.12, 5.12]", or
// "path planning: circle of 148 points (0.1 m), puma560-akb, tolerance 1 mm, stepwise".
std::string ProblemSummary(const v1::JobSpec& spec);

// "4 islands × 70, 10 elites, crossover 0.8, gaussian mutation, migration forward 0.2 every 5"
// (a path job's per-point GA by default: 1 × 40).
std::string GaSummary(const v1::JobSpec& spec);

// "20 generations, stall 50, tolerance 1e-06" (a path job by default: "30 generations per
// point").
std::string StoppingSummary(const v1::JobSpec& spec);

// "seeded from job 3's final population (280 rows)" or "seeded from job 3's 10 best", with the
// count the coordinator stores on submit.
std::string SeedSummary(const v1::SeedFrom& seed_from);

// A path job's result so far: "148/148 points, 0 outside the tolerance, error max 0.62 mm RMS
// 0.31 mm, planning 41.2 s; tracked: deviation max 3.1 mm RMS 1.2 mm".
std::string PathResultSummary(const v1::PathSummary& path);

}  // namespace pumatune::cli
