// Job specs to submit without writing a job file. Both tune the 35 diagonal genes on puma560-akb
// against the reference model; seed 1.
//   paper:   the paper's run (SPEC 5, Table 5): the step scenario, unlimited actuators, the
//            default bounds, 1 GA island of 70 with Table 5's operators (10 elites, crossover
//            fraction 0.8, rank scaling, stochastic uniform selection, scattered crossover,
//            Gaussian mutation clipped to the bounds), 20 generations.
//   default: a controller to deploy (issue "Tuning a control engineer would deploy"): step,
//            sinusoid and disturbance with Table 4 actuators, each J + kDefaultEffortWeight ·
//            effort under the hard requirements peak |τ_cmd| ≤ 0.95 τmax and, for the step and the
//            disturbance, overshoot ≤ 5 % and final error ≤ kDefaultFinalError, on the
//            nominal plant and with a 2.5 kg payload (worst case); projection (Kp, Kv ≥ 0),
//            anti-windup and σ-modification; bounds scaled by τmax; the search and budget below.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

// The default preset's choices (measured effect: tests/bench/README.md, "The default preset").
inline constexpr double kDefaultEffortWeight = 0.01;
inline constexpr double kDefaultPayloadOffsetZ = 0.05;  // m, along the flange's z axis
inline constexpr double kDefaultSigma = 0.1;            // 1/s
// Of tau_max: a margin for the plants the preset does not tune on.
inline constexpr double kDefaultPeakTorque = 0.95;
inline constexpr double kDefaultFinalError = 0.02;  // rad, of the step and the disturbance
inline constexpr double kDefaultRateLo = 1e-2, kDefaultRateHi = 1e5;
// One CMA-ES island whose generation 0 is its lambda = 4 + floor(3 ln 35) = 14 points, samples
// clipped to the box; the islands stop at kDefaultEvaluations (kDefaultGenerations of 14 unless
// an IPOP restart grows lambda), without the stall test, then a pattern-search polish of
// kDefaultPolishFraction of them from a mesh of kDefaultPolishMesh on the unit box (the polish's
// own default is 0.1) with the combined search step: 5,000 evaluations in all.
inline constexpr uint32_t kDefaultPopulation = 14;
inline constexpr uint64_t kDefaultEvaluations = 4000;
inline constexpr uint32_t kDefaultGenerations = 285;  // (4000 - 14) / 14, rounded up
inline constexpr double kDefaultPolishFraction = 0.25;
inline constexpr double kDefaultPolishMesh = 0.15;

std::vector<std::string> PresetNames();

// The preset's spec, with Table 5's values written out (the scenario's duration and step left
// to their defaults); INVALID_ARGUMENT "--preset: ..." for an unknown name.
absl::StatusOr<v1::JobSpec> Preset(const std::string& name);

}  // namespace pumatune::cli
