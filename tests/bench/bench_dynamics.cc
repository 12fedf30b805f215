// bench_dynamics: ns per ForwardDynamics call (friction on) for the plant variants of
// worker/robot/variant.h, on both PUMA 560 tables: the nominal model (closed form), an inertia
// scale (the closed form times rigid_body_scale) and a payload (the generic RNEA + CRBA), each
// with the L D Lᵀ solve; so the cost of simulating a payload variant is known.
//   bench_dynamics [--calls N] [--json]
// --calls sets the number of calls timed per model (2,000,000), in 5 rounds of which the
// fastest is printed.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "CLI/CLI.hpp"
#include "absl/strings/str_format.h"
#include "worker/flags/flag_or_env.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/robot/variant.h"
#include "worker/sim/portable_libm.h"

namespace {

using namespace pumatune;

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// ns per ForwardDynamics call over a drifting set of states: the least of kRounds rounds of
// calls / kRounds calls each, so that a busy machine perturbs the figure less.
constexpr int kRounds = 5;

double NsPerCall(const robot::Model& model, int calls) {
  robot::Data data;
  robot::Vector6 q = robot::Vector6::Constant(0.3), qd = robot::Vector6::Constant(0.1);
  const robot::Vector6 tau = robot::Vector6::Constant(1.0);
  const int per_round = std::max(1, calls / kRounds);
  double sink = 0, best = std::numeric_limits<double>::infinity();
  for (int round = 0; round < kRounds; ++round) {
    const double start = CpuSeconds();
    for (int k = 0; k < per_round; ++k) {
      q[k % robot::kDof] += 1e-6;
      sink += robot::ForwardDynamics(model, data, q, qd, tau)[0];
    }
    best = std::min(best, 1e9 * (CpuSeconds() - start) / per_round);
  }
  if (sink == 42.0) std::puts("");  // keeps the calls
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  pumatune::sim::UsePortableLibm(argv);  // libm as on every other machine (portable_libm.h)
  int calls = 2000000;
  bool json = false;
  CLI::App app(
      "ns per ForwardDynamics call (friction on) for the plant variants, on both PUMA 560 "
      "tables.",
      "bench_dynamics");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--calls", calls,
                 "Calls timed per model, in 5 rounds of which the fastest is printed")
      ->type_name("N")
      ->capture_default_str()
      ->transform(pumatune::flags::IntegerAtLeast(1));
  app.add_flag("--json", json, "Print one JSON object");
  if (std::optional<int> exit_code = pumatune::flags::Parse(app, argc, argv)) return *exit_code;

  const robot::PlantVariant variants[] = {
      {},
      {.inertia_scale = 1.1},
      {.payload_kg = 2.5, .payload_offset = robot::Vector3(0, 0, 0.05)},
  };
  const char* paths[] = {"closed form", "closed form, scaled", "generic RNEA + CRBA"};
  std::string rows;
  if (!json) std::printf("%-12s %-34s %-20s %10s\n", "model", "variant", "path", "ns/call");
  for (const absl::string_view name : robot::ModelNames()) {
    const robot::Model nominal = *robot::MakeModel(name);
    for (int k = 0; k < 3; ++k) {
      const robot::Model model = robot::ApplyVariant(nominal, variants[k]);
      const double ns = NsPerCall(model, calls);
      const std::string label = robot::PlantVariantName(variants[k]);
      if (json) {
        absl::StrAppendFormat(&rows,
                              "%s{\"model\": \"%s\", \"variant\": \"%s\", \"path\": \"%s\", "
                              "\"fd_ns\": %.1f}",
                              rows.empty() ? "" : ", ", name, label, paths[k], ns);
      } else {
        std::printf("%-12s %-34s %-20s %10.1f\n", std::string(name).c_str(), label.c_str(),
                    paths[k], ns);
      }
    }
  }
  if (json) std::printf("{\"calls\": %d, \"forward_dynamics\": [%s]}\n", calls, rows.c_str());
  return 0;
}
