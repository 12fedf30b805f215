// bench_sim: the default step scenario (5 s, dt 1 ms, RK4, friction on, hand-set gains) on one
// core. Prints the wall time per simulation, the simulated seconds per CPU second, and the ns per
// forward-dynamics call for the closed-form M and bias (the simulator's, closed_form/), for the
// generic chain's RNEA + CRBA, and for M from six RNEA columns, each with a Cholesky solve.
//   bench_sim [--runs N] [--calls N] [--json]
// --calls sets the number of forward-dynamics calls timed per method (2,000,000; a quarter of it
// for the RNEA columns), e.g. small for a run under callgrind.
#include <time.h>

#include <Eigen/Cholesky>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/portable_libm.h"
#include "worker/sim/simulator.h"

namespace {

using namespace pumatune;

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double WallSeconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// ns per call of `fd` over a fixed set of states.
template <typename Fd>
double NsPerCall(Fd fd, int calls) {
  robot::Vector6 q = robot::Vector6::Constant(0.3), qd = robot::Vector6::Constant(0.1);
  const robot::Vector6 tau = robot::Vector6::Constant(1.0);
  double sink = 0;
  const double start = CpuSeconds();
  for (int k = 0; k < calls; ++k) {
    q[k % robot::kDof] += 1e-6;
    sink += fd(q, qd, tau)[0];
  }
  const double ns = 1e9 * (CpuSeconds() - start) / calls;
  if (sink == 42.0) std::puts("");  // keeps the calls
  return ns;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  int runs = 200;
  int calls = 2000000;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
      calls = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_sim [--runs N] [--calls N] [--json]\n");
      return 2;
    }
  }
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data;
  const control::ReferenceModel ref;
  const control::MracGains gains =
      control::HandTunedGains(robot::Crba(model, data, robot::Qz()), ref.zeta, ref.omega);
  const sim::Scenario scenario = *sim::BuiltinScenario("step");

  double J = 0;
  const double cpu_start = CpuSeconds(), wall_start = WallSeconds();
  for (int r = 0; r < runs; ++r) J = sim::Simulate(model, scenario, gains)->J;
  const double cpu = CpuSeconds() - cpu_start, wall = WallSeconds() - wall_start;
  const double wall_per_sim = wall / runs;
  const double realtime_factor = scenario.duration * runs / cpu;

  const double ns_closed_form = NsPerCall(
      [&](const robot::Vector6& q, const robot::Vector6& qd, const robot::Vector6& tau) {
        return robot::ForwardDynamics(model, data, q, qd, tau);
      },
      calls);
  robot::Model generic = model;
  generic.closed_form = nullptr;
  const double ns_crba = NsPerCall(
      [&](const robot::Vector6& q, const robot::Vector6& qd, const robot::Vector6& tau) {
        return robot::ForwardDynamics(generic, data, q, qd, tau);
      },
      calls);
  const double ns_rnea_columns = NsPerCall(
      [&](const robot::Vector6& q, const robot::Vector6& qd, const robot::Vector6& tau) {
        const robot::Matrix6 M = robot::MassMatrixByRnea(model, data, q);
        const robot::Vector6 bias = robot::Rnea(model, data, q, qd, robot::Vector6::Zero());
        return robot::Vector6(M.llt().solve(tau - bias));
      },
      calls / 4);

  if (json) {
    std::printf(
        "{\"scenario\": \"step\", \"runs\": %d, \"J\": %.17g, \"wall_time_per_sim_s\": %.6g, "
        "\"realtime_factor\": %.1f, \"fd_ns_closed_form\": %.1f, \"fd_ns_crba_cholesky\": %.1f, "
        "\"fd_ns_rnea_columns\": %.1f}\n",
        runs, J, wall_per_sim, realtime_factor, ns_closed_form, ns_crba, ns_rnea_columns);
  } else {
    std::printf("step scenario, 5 s at dt 1 ms, RK4, friction on, %d runs, J = %.9g\n", runs, J);
    std::printf("wall time per simulation      %10.3f ms\n", 1e3 * wall_per_sim);
    std::printf("simulated s per CPU s         %10.1f x real time\n", realtime_factor);
    std::printf("forward dynamics, closed form %10.1f ns/call\n", ns_closed_form);
    std::printf("forward dynamics, CRBA + Chol. %10.1f ns/call\n", ns_crba);
    std::printf("forward dynamics, RNEA cols   %10.1f ns/call\n", ns_rnea_columns);
  }
  return 0;
}
