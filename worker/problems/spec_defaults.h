// The one home of a JobSpec's defaults, the values job.proto and ga.proto state for a field left
// at 0, unset, UNSPECIFIED or empty. FillDefaults writes them into the spec: the coordinator stores
// the spec filled (so that what is stored is what runs, and what `pumatune show` prints), compiles
// the filled spec (server/jobs/spec/job_spec.h CompileJob), and the CLI prints what the spec says.
// Units are SI (s, m, rad, 1/J).
//
// Filled:
//   GaOptions, paper Table 5 (islands of 70, 10 elites, crossover fraction 0.8, gaussian mutation)
//   with MATLAB ga's defaults where the table is silent (mutationgaussian's scale and shrink 1,
//   clipped to the bounds; migration forward, fraction 0.2; stall generations 50, function
//   tolerance 1e-6), and ours: 4 islands (SPEC 5's default archipelago), migration every 5
//   generations (MATLAB's is 20), 20 generations (SPEC 5), verification of the elites; elite_count
//   at most population_size - 1; each UNSPECIFIED island algorithm GA. A path job's per-point GA
//   (SPEC 6): 1 island of 40, mutation scale 0.1, 30 generations per point (the reasons are in
//   server/path/point_planner.h). With CMA-ES islands: sigma0 0.5 (pagmo2's), 9 IPOP restarts
//   each doubling lambda (Auger and Hansen 2005). With NSGA-II islands: SBX eta_c 15, polynomial
//   mutation eta_m 20, crossover probability 0.9.
//   MracTuning (SPEC 2-4): model puma560-akb, diagonal parameterization, J against the reference
//   model, the mean over plant variants; no scenarios: one "step"; each scenario weight 1,
//   duration_s 5, dt_s 1e-3, unlimited actuators, dopri5.
//   BenchmarkProblem: rastrigin, dimension 10, lo = hi = 0: [-5.12, 5.12] (ZDT1: [0, 1]).
//   PathPlanning (SPEC 6): model puma560-akb, diagonal parameterization; a built-in shape a circle
//   of 148 points (the paper's §V) of size_m 0.1; tolerance_m 1e-3, lambda 1, step_bound 0.05
//   each, segment_time_s 0.1, stepwise tracking with hold_s 0.5, dt_s 1e-3, unlimited actuators,
//   dopri5. `points` of given waypoints is their count, whatever it was: job.proto has the
//   coordinator set it to N on submit (it is the one value FillDefaults may change).
// Left as they are:
//   values derived from the problem: CmaesOptions.lambda 0 (4 + floor(3 ln n)),
//   Nsga2Options.mutation_probability 0 (1 / n), max_step_s 0 (duration / 50, sim's rule),
//   PathPlanning.start empty (the model's start, path::DefaultStart);
//   the solver's tolerances rtol and atol (sim::kDefaultRtol, kDefaultAtol; RK4 has none);
//   absences that mean "none" or "off" rather than a value: fitness_limit, max_time_s 0,
//   polish.budget_fraction 0, seed_from, gene bounds, plant variants, terms (J alone), adaptation,
//   the hand-set gains of a path job without gains;
//   what another module resolves with its own documented default: PolishOptions.initial_mesh and
//   mesh_tolerance (server/ga/polish/pattern_search.h), the robustness messages' fields
//   (ObjectiveTerms, Requirement, PlantVariant, GainBox: tuning_mapping.h);
//   the CmaesOptions and Nsga2Options of a job without such islands (no island reads them);
//   a JobSpec without a problem, which gets nothing: CompileJob rejects it, and a damaged job in
//   a list carries no spec.
// FillDefaults is idempotent and checks nothing (a value out of range stays for CompileJob to
// name); compiling a filled spec gives the same job as compiling it unfilled.
#pragma once

#include <cstdint>

#include "absl/strings/string_view.h"
#include "pumatune/v1/job.pb.h"
#include "worker/robot/puma560.h"

namespace pumatune::problems {
namespace defaults {

// GaOptions and Stopping of an MRAC tuning or benchmark job.
inline constexpr uint32_t kIslands = 4;
inline constexpr uint32_t kPopulation = 70;
inline constexpr uint32_t kEliteCount = 10;
inline constexpr double kCrossoverFraction = 0.8;
inline constexpr double kMutationScale = 1.0;
inline constexpr double kMutationShrink = 1.0;
inline constexpr uint32_t kMigrationInterval = 5;  // generations
inline constexpr double kMigrationFraction = 0.2;
inline constexpr uint32_t kGenerations = 20;
inline constexpr uint32_t kStallGenerations = 50;
inline constexpr double kFunctionTolerance = 1e-6;
// A path job's per-point GA; the rest as above.
inline constexpr uint32_t kPathIslands = 1;
inline constexpr uint32_t kPathPopulation = 40;
inline constexpr double kPathMutationScale = 0.1;
inline constexpr uint32_t kPathGenerations = 30;  // per point
// CMA-ES and NSGA-II islands.
inline constexpr double kCmaesSigma0 = 0.5;
inline constexpr uint32_t kCmaesMaxRestarts = 9;
inline constexpr double kCmaesPopulationGrowth = 2.0;
inline constexpr double kNsga2EtaC = 15.0;
inline constexpr double kNsga2EtaM = 20.0;
inline constexpr double kNsga2CrossoverProbability = 0.9;

// MracTuning and its scenarios.
inline constexpr absl::string_view kModel = robot::kPuma560Akb;
inline constexpr absl::string_view kScenario = "step";
inline constexpr double kScenarioWeight = 1.0;
inline constexpr double kScenarioDuration = 5.0;  // s
inline constexpr double kScenarioDt = 1e-3;       // s

// BenchmarkProblem.
inline constexpr uint32_t kBenchmarkDimension = 10;
inline constexpr double kBenchmarkLo = -5.12, kBenchmarkHi = 5.12;
inline constexpr double kZdt1Lo = 0.0, kZdt1Hi = 1.0;

// PathPlanning.
inline constexpr uint32_t kPathPoints = 148;
inline constexpr double kPathSize = 0.1;         // m
inline constexpr double kPathTolerance = 1e-3;   // m
inline constexpr double kPathLambda = 1.0;       // 1/J
inline constexpr double kPathStepBound = 0.05;   // rad, each joint
inline constexpr double kPathSegmentTime = 0.1;  // s
inline constexpr double kPathHold = 0.5;         // s
inline constexpr double kPathDt = 1e-3;          // s

}  // namespace defaults

// Writes every default above into `spec` where the field is left to it.
void FillDefaults(v1::JobSpec& spec);

// `spec` with its defaults filled in.
v1::JobSpec WithDefaults(v1::JobSpec spec);

}  // namespace pumatune::problems
