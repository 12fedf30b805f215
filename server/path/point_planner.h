// The GA of one path point (SPEC 6, paper §IV eq. 28, Fig. 20): θ_k = argmin f(θ) over the six
// joint angles, with the fitness f of worker/path/point_fitness.h computed by whatever
// ga::BatchEvaluator the caller gives (a thread pool in process, the worker pool remotely).
// Units: rad.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "server/ga/evaluator.h"
#include "server/ga/options.h"

namespace pumatune::planner {

struct PointSearch {
  int index = 1;                                         // k, 1..N
  std::array<double, 6> previous{};                      // θ_{k−1}, rad
  std::optional<std::array<double, 6>> before_previous;  // θ_{k−2} when k ≥ 2, for seeding
  std::array<double, 6> step_bound{};                    // ε_i, rad, > 0
  std::array<double, 6> q_min{}, q_max{};                // joint limits, rad
  ga::Options options;  // from the job: islands, population, generations, stopping; seed = job's
};

// The GA options of a path job's points when the job leaves them unset (PathPlanning in
// job.proto, problems::defaults in worker/problems/spec_defaults.h): one island of 40 for 30
// generations, Gaussian mutation of scale 0.1, Table 5's operators otherwise. Scale 0.1 (σ = 0.1 ·
// 2ε = 10 mrad at first, shrinking to 0) rather than the tuning default 1, whose σ spans the
// whole box, so that points end within the tolerance (measured: worker/path/README.md).
ga::Options DefaultPointOptions();

struct PointGeneration {
  int generation = 0;
  double best = 0;  // lowest score over the islands
  double mean = 0;  // over every individual of every island
  int64_t evaluations = 0;
};

struct PointResult {
  std::vector<double> theta;  // the best θ, rad
  double fitness = 0;
  std::vector<double> diagnostics;  // of the best, as the evaluator returned them
  int generations = 0;              // the last generation run
  int64_t evaluations = 0;
  std::vector<PointGeneration> history;  // generations 0..generations
  double wall_time_s = 0;
};

// Runs the GA of point k. Genes θ1..θ6, bounded by [θ_{k−1} − ε, θ_{k−1} + ε] ∩ [q_min, q_max]:
// eq. 28's step constraint as exact bounds. Island 0 is seeded with θ_{k−1}, then (given θ_{k−2})
// the extrapolation 2θ_{k−1} − θ_{k−2} clipped to the bounds, then kSeedNeighbours points drawn
// about each with σ = ε / 10 (clipped); the rest of the population is created uniformly.
// The GA's seed is PointSeed(options.seed, k), so every point has its own random streams and its
// result depends only on (seed, k, θ_{k−1}, θ_{k−2}) and the fitness, whatever the evaluator's
// thread count. INVALID_ARGUMENT for bounds that are empty or not finite or bad options,
// CANCELLED once cancelled() returns true, or the evaluator's error.
absl::StatusOr<PointResult> PlanPoint(const PointSearch& search, ga::BatchEvaluator* evaluator,
                                      std::function<bool()> cancelled);

// The seed of point k's GA: SplitMix64(SplitMix64(job_seed) ^ k), a bijection in k for a job
// seed, so points never share streams.
uint64_t PointSeed(uint64_t job_seed, int k);

// The seeds' neighbours in the initial population: kSeedNeighbours per seed at each scale σ / ε.
inline constexpr int kSeedNeighbours = 3;
inline constexpr std::array<double, 3> kSeedScales = {1e-1, 1e-2, 1e-3};

}  // namespace pumatune::planner
