// Small job specs for the integration tests: MRAC tuning as Table 5 (the paper preset) with fewer
// individuals and generations, and the near-zero-cost Rastrigin benchmark.
#pragma once

#include <cstdint>

#include "pumatune/v1/job.pb.h"

namespace pumatune::integration {

// The paper's step scenario cut to kMracDuration (unlimited actuators), Gaussian mutation, elites
// 2, CF 0.8, forward migration every 2 generations.
inline constexpr double kMracDuration = 1.0;  // s
v1::JobSpec MracJob(uint64_t seed, uint32_t generations, uint32_t islands, uint32_t population);

// MracJob whose every genome diverges: strongly negative velocity gains on every joint, with a
// slow adaptation of Kv (β in [1, 10]), give positive feedback that grows at |Kv|/M ≈ 5000 1/s
// whatever the rest. (With fast adaptation, β up to 1e9, Kv(t) turns positive within
// milliseconds and the true closed loop is stable.)
v1::JobSpec DivergingMracJob(uint64_t seed, uint32_t generations, uint32_t islands,
                             uint32_t population);

// MracJob with 2 islands of 20: a GA island and a CMA-ES island (lambda 4 + floor(3 ln 35) = 14).
v1::JobSpec MixedMracJob(uint64_t seed, uint32_t generations);

// MracJob with 2 islands of 20 and a hybrid polish of 50 % of their evaluations (4 polls of 70).
v1::JobSpec PolishedMracJob(uint64_t seed, uint32_t generations);

// ZDT1 in 10 dimensions on NSGA-II islands minimising f1 and f2, migrating every 2 generations.
v1::JobSpec Zdt1Job(uint64_t seed, uint32_t generations, uint32_t islands, uint32_t population);

// MracJob on NSGA-II islands minimising J and effort (int |tau / tau_max|^2 dt).
v1::JobSpec Nsga2MracJob(uint64_t seed, uint32_t generations, uint32_t islands,
                         uint32_t population);

// Rastrigin in 10 dimensions, with the same GA options as MracJob.
v1::JobSpec BenchmarkJob(uint64_t seed, uint32_t generations, uint32_t islands,
                         uint32_t population);
// Rastrigin-10 on 2 islands of 10 for 30 generations, with a hybrid polish of 50 % of the
// islands' evaluations, which max evaluations (100; generation 0 simulates 20) ends within a few
// generations: the polish starts long before generation 30.
v1::JobSpec EarlyPolishedBenchmarkJob(uint64_t seed);

}  // namespace pumatune::integration
