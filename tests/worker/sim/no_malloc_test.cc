// The simulation loop allocates nothing: built with EIGEN_RUNTIME_NO_MALLOC and assertions on,
// any Eigen heap allocation inside Simulator::Step aborts; and a counting global operator new
// sees no allocation at all across the steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/simulator.h"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "no_malloc_test must be built with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace pumatune::sim {
namespace {

using control::Parameterization;

class NoMalloc
    : public ::testing::TestWithParam<std::tuple<const char*, Parameterization, SolverKind>> {};

TEST_P(NoMalloc, StepAllocatesNothing) {
  const auto [name, parameterization, solver] = GetParam();
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data;
  const control::ReferenceModel ref;
  control::MracGains gains =
      control::HandTunedGains(robot::Crba(model, data, robot::Qz()), ref.zeta, ref.omega);
  gains.parameterization = parameterization;
  gains.rate = {10, 1, 1, 1, 1};
  Scenario scenario = *BuiltinScenario(name);
  scenario.actuators.mode = ActuatorMode::kTable4;
  scenario.solver.kind = solver;
  Simulator simulator(model, scenario, gains);
  const long before = g_allocations.load();
  int steps = 0;
  while (simulator.Step()) ++steps;
  EXPECT_EQ(g_allocations.load() - before, 0);
  const Diagnostics d = simulator.Run().diagnostics;
  EXPECT_FALSE(d.diverged || d.stiff);
  if (solver == SolverKind::kRk4) {
    EXPECT_EQ(steps, 5000);
  } else {
    // The dopri5 run took its steps and located saturation edges (Table 4 actuators).
    EXPECT_EQ(steps + 1, d.solver.steps_accepted);
    EXPECT_GT(d.solver.saturation_edges, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, NoMalloc,
    ::testing::Combine(::testing::Values("step", "sinusoid", "disturbance"),
                       ::testing::Values(Parameterization::kDiagonal, Parameterization::kFull),
                       ::testing::Values(SolverKind::kDopri5, SolverKind::kRk4)));

}  // namespace
}  // namespace pumatune::sim
