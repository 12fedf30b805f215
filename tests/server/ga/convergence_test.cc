#include <cstdio>

#include "gtest/gtest.h"
#include "server/ga/engine.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/server/ga/test_support.h"

namespace pumatune::ga {
namespace {

double BestAfterRun(double (*f)(absl::Span<const double>), int n_genes, double bound,
                    const Options& o) {
  ThreadPoolEvaluator pool = *ThreadPoolEvaluator::Create(2, [f](absl::Span<const double> g) {
    return Evaluation{f(g), {}};
  });
  absl::StatusOr<Engine> engine =
      Engine::Create(testing::BoxProblem(n_genes, -bound, bound), o, &pool);
  EXPECT_TRUE(engine.ok()) << engine.status();
  absl::StatusOr<Outcome> out = engine->Run();
  EXPECT_TRUE(out.ok());
  std::printf("seed %llu: best %.6g after %d generations, %lld evaluations\n",
              static_cast<unsigned long long>(o.seed), out->fitness, out->generation,
              static_cast<long long>(out->evaluations));
  return out->fitness;
}

Options IslandOptions(uint64_t seed, int generations) {
  Options o;  // 4 islands of 70, Table 5 operators, migration every 5.
  o.seed = seed;
  o.stopping.generations = generations;
  o.stopping.stall_generations = generations;
  return o;
}

// Thresholds, 4 islands of 70 (Table 5 operators, migration every 5) for 200 generations,
// about 24k-30k evaluations after the cache. From a start near f = 100 (Rastrigin) and 260
// (sphere), seeds 1-3 reach 0.31-1.03 on Rastrigin-10 and 0.24-0.54 on Sphere-30; the bounds
// leave a factor of about two. Gaussian sigma starts at the full range and shrinks linearly to
// 0 at G, so precision comes late (MATLAB's schedule).
constexpr double kRastrigin10Max = 2.0;
constexpr double kSphere30Max = 1.0;

TEST(GaConvergence, Rastrigin10) {
  for (uint64_t seed : {1, 2, 3}) {
    EXPECT_LT(BestAfterRun(testing::Rastrigin, 10, 5.12, IslandOptions(seed, 200)),
              kRastrigin10Max);
  }
}

TEST(GaConvergence, Sphere30) {
  for (uint64_t seed : {1, 2, 3}) {
    EXPECT_LT(BestAfterRun(testing::Sphere, 30, 5.12, IslandOptions(seed, 200)), kSphere30Max);
  }
}

}  // namespace
}  // namespace pumatune::ga
