// bench_sim: the default step scenario (5 s, friction on) on one core, for the hand-set gains,
// the paper preset's tuned best and the Table 4 tuned best (tests/data), each with dopri5 at
// the default tolerances and with RK4 at dt = 1 ms. Prints per case and solver the simulated
// seconds per CPU second, the accepted and rejected steps, J, and J's relative error against a
// reference (dopri5 at rtol 1e-12, atol 1e-14); then the ns per forward-dynamics call for the
// closed-form M and bias (the simulator's, closed_form/), for the generic chain's RNEA + CRBA,
// and for M from six RNEA columns, each with a Cholesky solve.
// With --genomes N, it also simulates N random genomes (uniform in the default bounds, log10
// for log-scale genes) on the step and sinusoid scenarios with both actuator modes, and prints
// how many J are within 0.1 % of the reference at the default tolerances, their median and
// worst relative error, and how many runs the reference stopped as diverged or stiff.
//   bench_sim [--runs N] [--calls N] [--genomes N] [--json]
// --calls sets the number of forward-dynamics calls timed per method (2,000,000; a quarter of it
// for the RNEA columns), e.g. small for a run under callgrind.
#include <time.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_format.h"
#include "tests/data/tuned_gains.h"
#include "worker/flags/flag_or_env.h"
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

struct Case {
  const char* name;
  control::MracGains gains;
  sim::ActuatorMode actuators;
};

struct Figures {
  double realtime_factor, J, J_error;
  long steps_accepted, steps_rejected;
  double min_step;
  long saturation_edges;
};

Figures Measure(const robot::Model& model, const Case& c, sim::SolverKind solver, int runs) {
  sim::Scenario scenario = *sim::BuiltinScenario("step");
  scenario.actuators.mode = c.actuators;
  sim::Scenario reference = scenario;
  reference.solver.rtol = 1e-12;
  reference.solver.atol = 1e-14;
  const double J_ref = sim::Simulate(model, reference, c.gains)->J;
  scenario.solver.kind = solver;
  sim::SimResult result;
  const double cpu_start = CpuSeconds();
  for (int r = 0; r < runs; ++r) result = *sim::Simulate(model, scenario, c.gains);
  const double cpu = CpuSeconds() - cpu_start;
  const sim::SolverStats& stats = result.diagnostics.solver;
  return {scenario.duration * runs / cpu,
          result.J,
          std::abs(result.J - J_ref) / J_ref,
          stats.steps_accepted,
          stats.steps_rejected,
          stats.min_step,
          stats.saturation_edges};
}

// J's relative error at the default tolerances over random genomes.
struct Spread {
  int runs = 0, within = 0, stopped = 0;
  double median = 0, worst = 0;
};

Spread RandomGenomes(const robot::Model& model, int genomes) {
  const std::vector<control::Gene> genes =
      control::DefaultGenes(control::Parameterization::kDiagonal);
  std::mt19937_64 bits(20261215);
  const auto uniform = [&bits] { return static_cast<double>(bits() >> 11) * 0x1p-53; };
  std::vector<double> errors;
  Spread spread;
  for (int g = 0; g < genomes; ++g) {
    std::vector<double> genome;
    for (const control::Gene& gene : genes) {
      const double u = uniform();
      genome.push_back(gene.log_scale ? gene.lo * std::pow(gene.hi / gene.lo, u)
                                      : gene.lo + (gene.hi - gene.lo) * u);
    }
    const control::MracGains gains =
        *control::GainsFromGenome(control::Parameterization::kDiagonal, genome);
    for (const char* name : {"step", "sinusoid"}) {
      for (sim::ActuatorMode mode : {sim::ActuatorMode::kUnlimited, sim::ActuatorMode::kTable4}) {
        sim::Scenario scenario = *sim::BuiltinScenario(name);
        scenario.actuators.mode = mode;
        sim::Scenario reference = scenario;
        reference.solver.rtol = 1e-12;
        reference.solver.atol = 1e-14;
        const sim::SimResult ref = *sim::Simulate(model, reference, gains);
        if (ref.diagnostics.diverged || ref.diagnostics.stiff) {
          ++spread.stopped;
          continue;
        }
        const double J = sim::Simulate(model, scenario, gains)->J;
        errors.push_back(std::abs(J - ref.J) / ref.J);
      }
    }
  }
  spread.runs = static_cast<int>(errors.size());
  if (errors.empty()) return spread;
  std::sort(errors.begin(), errors.end());
  spread.within = static_cast<int>(
      std::count_if(errors.begin(), errors.end(), [](double e) { return e <= 1e-3; }));
  spread.median = errors[errors.size() / 2];
  spread.worst = errors.back();
  return spread;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  int runs = 50;
  int calls = 2000000;
  int genomes = 0;
  bool json = false;
  CLI::App app(
      "The default step scenario on one core for the hand-set and tuned gains, dopri5 and "
      "RK4; then ns per forward-dynamics call for each method.",
      "bench_sim");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--runs", runs, "Simulations timed per row")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_option("--calls", calls,
                 "Forward-dynamics calls timed per method (a quarter of it for the RNEA columns)")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(4));
  app.add_option("--genomes", genomes,
                 "Random genomes also simulated on the step and sinusoid, both actuator modes, "
                 "against the reference; 0: none")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(0));
  app.add_flag("--json", json, "Print one JSON object");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return *exit_code;
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data;
  const control::ReferenceModel ref;
  const std::vector<Case> cases = {
      {"hand-set",
       control::HandTunedGains(robot::Crba(model, data, robot::Qz()), ref.zeta, ref.omega),
       sim::ActuatorMode::kUnlimited},
      {"paper-tuned", *testdata::TunedGains("paper_seed1_unlimited"),
       sim::ActuatorMode::kUnlimited},
      {"table4-tuned", *testdata::TunedGains("paper_seed1_table4"), sim::ActuatorMode::kTable4},
  };

  std::string rows;
  if (!json) {
    std::printf(
        "step scenario, 5 s, friction on, %d runs per row; dopri5 at rtol %g, atol %g; "
        "RK4 at dt 1 ms\n",
        runs, sim::kDefaultRtol, sim::kDefaultAtol);
    std::printf("%-13s %-7s %10s %9s %9s %12s %6s %18s %10s\n", "gains", "solver", "x realtime",
                "accepted", "rejected", "min step s", "edges", "J", "J error");
  }
  for (const Case& c : cases) {
    for (sim::SolverKind solver : {sim::SolverKind::kDopri5, sim::SolverKind::kRk4}) {
      const Figures f = Measure(model, c, solver, runs);
      const std::string name = sim::SolverKindName(solver);
      if (json) {
        absl::StrAppendFormat(
            &rows,
            "%s{\"gains\": \"%s\", \"actuators\": \"%s\", \"solver\": \"%s\", "
            "\"realtime_factor\": %.1f, \"steps_accepted\": %d, "
            "\"steps_rejected\": %d, \"min_step_s\": %.6g, \"saturation_edges\": %d, "
            "\"J\": %.17g, \"J_rel_error\": %.3g}",
            rows.empty() ? "" : ", ", c.name, sim::ActuatorModeName(c.actuators), name,
            f.realtime_factor, f.steps_accepted, f.steps_rejected, f.min_step, f.saturation_edges,
            f.J, f.J_error);
      } else {
        std::printf("%-13s %-7s %10.1f %9ld %9ld %12.3g %6ld %18.12g %10.2e\n", c.name,
                    name.c_str(), f.realtime_factor, f.steps_accepted, f.steps_rejected, f.min_step,
                    f.saturation_edges, f.J, f.J_error);
      }
    }
  }

  const Spread spread = RandomGenomes(model, genomes);
  if (genomes > 0 && !json) {
    std::printf(
        "%d random genomes: %d of %d runs with J within 0.1 %% (median error %.2e, worst "
        "%.2e); the reference stopped %d runs (diverged or stiff)\n",
        genomes, spread.within, spread.runs, spread.median, spread.worst, spread.stopped);
  }

  const double ns_closed_form = NsPerCall(
      [&](const robot::Vector6& q, const robot::Vector6& qd, const robot::Vector6& tau) {
        return robot::ForwardDynamics(model, data, q, qd, tau);
      },
      calls);
  const robot::Model generic = model.WithGenericDynamics();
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
        "{\"scenario\": \"step\", \"runs\": %d, \"rtol\": %g, \"atol\": %g, \"cases\": [%s], "
        "\"random_genomes\": {\"genomes\": %d, \"runs\": %d, \"within_0.1%%\": %d, "
        "\"median_rel_error\": %.3g, \"worst_rel_error\": %.3g, \"reference_stopped\": %d}, "
        "\"fd_ns_closed_form\": %.1f, \"fd_ns_crba_cholesky\": %.1f, "
        "\"fd_ns_rnea_columns\": %.1f}\n",
        runs, sim::kDefaultRtol, sim::kDefaultAtol, rows.c_str(), genomes, spread.runs,
        spread.within, spread.median, spread.worst, spread.stopped, ns_closed_form, ns_crba,
        ns_rnea_columns);
  } else {
    std::printf("forward dynamics, closed form %10.1f ns/call\n", ns_closed_form);
    std::printf("forward dynamics, CRBA + Chol. %10.1f ns/call\n", ns_crba);
    std::printf("forward dynamics, RNEA cols   %10.1f ns/call\n", ns_rnea_columns);
  }
  return 0;
}
