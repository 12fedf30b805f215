#include "tests/bench/search_runs.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <utility>

#include "absl/strings/str_cat.h"
#include "client/files/presets.h"
#include "server/ga/cmaes/cmaes.h"
#include "server/ga/engine.h"
#include "server/ga/operators/creation.h"
#include "server/ga/random.h"
#include "tests/bench/pagmo_problem.h"

namespace pumatune::bench {
namespace {

// Individuals per island, or per pagmo population, unless the algorithm's row says otherwise.
constexpr int kPopulation = 70;

// ---- The project's: ga::Engine on the objective's compiled options, reshaped by a row of
// kProjectAlgorithms (a hybrid is one more row).

// One island per algorithm, each of kPopulation (a CMA-ES island's generation 0).
template <typename... Algorithms>
void Islands(ga::Options& o, Algorithms... algorithms) {
  o.islands = sizeof...(algorithms);
  o.population_size = kPopulation;
  o.algorithms = {algorithms...};
}

struct ProjectAlgorithm {
  const char* name;
  void (*shape)(ga::Options& o);
  // Of the budget left to the hybrid polish (server/ga/hybrid_polish.h); the islands get the
  // rest. kFromShape: the fraction the shape's options set.
  double polish = 0.0;
};

constexpr double kFromShape = -1.0;

constexpr ga::Algorithm kGa = ga::Algorithm::kGa, kCmaes = ga::Algorithm::kCmaes;

// The default preset's search (client/files/presets.h) as the coordinator compiles it: its
// islands, their algorithms and sizes, elites, crossover, mutation, migration and polish, on any
// objective. Its stopping is the budget's.
void DefaultPresetSearch(ga::Options& o) {
  static const ga::Options preset = [] {
    absl::StatusOr<CompiledPreset> compiled = CompilePreset(*cli::Preset("default"));
    if (!compiled.ok()) {
      std::fprintf(stderr, "bench_search: the default preset: %s\n",
                   compiled.status().ToString().c_str());
      std::exit(1);
    }
    return compiled->options;
  }();
  o.islands = preset.islands;
  o.population_size = preset.population_size;
  o.elite_count = preset.elite_count;
  o.crossover_fraction = preset.crossover_fraction;
  o.mutation = preset.mutation;
  o.migration = preset.migration;
  o.algorithms = preset.algorithms;
  o.cmaes = preset.cmaes;
  o.polish = preset.polish;
}

// The default preset's search with its polish changed: poll only (no search step) from a first
// mesh D_0 of kMeshPercent / 100 on the unit box, the same with the search step, or poll only
// from 0.1 with kPolishPercent % of the islands' evaluations.
template <int kMeshPercent>
void DefaultWithMesh(ga::Options& o) {
  DefaultPresetSearch(o);
  o.polish.initial_mesh = kMeshPercent / 100.0;
  o.polish.combined_search = false;
}
template <int kMeshPercent>
void DefaultWithSearch(ga::Options& o) {
  DefaultWithMesh<kMeshPercent>(o);
  o.polish.combined_search = true;
}
template <int kPolishPercent>
void DefaultWithPolish(ga::Options& o) {
  DefaultWithMesh<10>(o);
  o.polish.budget_fraction = kPolishPercent / 100.0;
}

void Cmaes(ga::Options& o) { Islands(o, kCmaes); }
void Mixed(ga::Options& o) { Islands(o, kGa, kCmaes, kGa, kCmaes); }
// Generation 0 of lambda points, as pagmo's cmaes-14.
void CmaesN14(ga::Options& o) {
  Islands(o, kCmaes);
  o.population_size = 14;
  o.elite_count = 1;
}
// A shape's CMA-ES islands with their samples clipped to the box, as pagmo's force_bounds.
template <void (*Shape)(ga::Options&)>
void Clipped(ga::Options& o) {
  Shape(o);
  o.cmaes.repair = ga::cmaes::Repair::kClip;
}

const ProjectAlgorithm kProjectAlgorithms[] = {
    {"default", DefaultPresetSearch, kFromShape},  // what `--preset default` runs
    {"default-mesh2", DefaultWithMesh<2>, kFromShape},
    {"default-mesh5", DefaultWithMesh<5>, kFromShape},
    {"default-mesh10", DefaultWithMesh<10>, kFromShape},  // the polish's own D_0
    {"default-mesh15", DefaultWithMesh<15>, kFromShape},
    {"default-mesh20", DefaultWithMesh<20>, kFromShape},
    {"default-mesh40", DefaultWithMesh<40>, kFromShape},
    {"default-ps50", DefaultWithPolish<50>, kFromShape},
    {"default-mesh10-cs", DefaultWithSearch<10>, kFromShape},
    {"default-mesh15-cs", DefaultWithSearch<15>, kFromShape},
    {"ga-1x70", [](ga::Options& o) { Islands(o, kGa); }},  // the paper's shape
    {"ga-4x70", [](ga::Options& o) { Islands(o, kGa, kGa, kGa, kGa); }},
    {"cmaes", Cmaes},
    {"mixed", Mixed},
    {"cmaes-n14", CmaesN14},
    {"cmaes-clip", Clipped<Cmaes>},
    {"cmaes-n14-clip", Clipped<CmaesN14>},
    {"ga-1x70+ps", [](ga::Options& o) { Islands(o, kGa); }, 0.2},
    {"cmaes+ps", Cmaes, 0.2},
    {"cmaes-clip+ps", Clipped<Cmaes>, 0.2},
    {"cmaes-n14-clip+ps", Clipped<CmaesN14>, 0.2},
    {"mixed-clip+ps", Clipped<Mixed>, 0.2},
    {"mixed+ps", Mixed, 0.2},
};

// The generations `budget` buys at the islands' nominal rate: generation 0 evaluates N per
// island, each later one N - elite_count children per GA island and the initial lambda per
// CMA-ES island. Not more: a GA island's mutation shrinks to 0 at stopping.generations
// (operators/mutation.h), and this keeps that schedule spanning the budget as it spans a
// preset's generations (budgets 1236 and 4963 give the 1x70 and 4x70 shapes the paper's 20).
// Children the fitness cache answers can leave a little of the budget unspent; IPOP restarts
// (a larger lambda) spend it before the last generation, when the budget stops the run.
int Generations(const ga::Options& o, int n_genes, int64_t budget) {
  int64_t per_generation = 0;
  for (int k = 0; k < o.islands; ++k) {
    per_generation += o.algorithm(k) == kGa ? o.population_size - o.elite_count
                                            : ga::cmaes::InitialLambda(o.cmaes, n_genes);
  }
  const int64_t after_initial =
      std::max<int64_t>(0, budget - int64_t{o.islands} * o.population_size);
  return static_cast<int>(
      std::max<int64_t>(1, (after_initial + per_generation - 1) / per_generation));
}

absl::Status SearchEngine(const ProjectAlgorithm& a, const CompiledPreset& objective, uint64_t seed,
                          BudgetedEvaluator& evaluator) {
  ga::Options o = objective.options;
  a.shape(o);
  o.seed = seed;
  o.initial_population.clear();
  o.stopping = {};  // no fitness or time limit
  // The polish takes budget_fraction of what the islands spent: a / (1 - a) of theirs is a of
  // the whole.
  const double fraction = a.polish == kFromShape ? o.polish.budget_fraction : a.polish;
  if (a.polish == kFromShape) {
    o.polish.budget_fraction = fraction;
  } else {
    o.polish.budget_fraction = fraction / (1.0 - fraction);
  }
  const double islands_share = a.polish == kFromShape ? 1.0 / (1.0 + fraction) : 1.0 - fraction;
  const int64_t islands_budget =
      std::llround(islands_share * static_cast<double>(evaluator.budget()));
  o.stopping.generations = Generations(o, objective.problem.n_genes(), islands_budget);
  o.stopping.stall_generations = std::numeric_limits<int>::max();
  absl::StatusOr<ga::Engine> engine = ga::Engine::Create(objective.problem, o, &evaluator);
  if (!engine.ok()) return engine.status();
  engine->set_cancel([&evaluator] { return evaluator.exhausted(); });
  return engine->Run().status();
}

// ---- pagmo's, with its defaults but the seed, and force_bounds for the two that would
// otherwise sample outside the box (cmaes, xnes: clipped to it, pagmo's repair).

struct PagmoAlgorithm {
  const char* name;
  unsigned population;  // lambda, for cmaes and xnes
  pagmo::algorithm (*make)(unsigned generations, unsigned seed);
};

pagmo::algorithm Cmaes(unsigned generations, unsigned seed) {
  return pagmo::algorithm(
      pagmo::cmaes(generations, -1, -1, -1, -1, .5, 1e-6, 1e-6, false, true, seed));
}

const PagmoAlgorithm kPagmoAlgorithms[] = {
    {"sga", kPopulation,
     [](unsigned g, unsigned s) {
       return pagmo::algorithm(
           pagmo::sga(g, .9, 1., .02, 1., 2u, "exponential", "polynomial", "tournament", s));
     }},
    {"pso", kPopulation,
     [](unsigned g, unsigned s) {
       return pagmo::algorithm(pagmo::pso(g, .7298, 2.05, 2.05, .5, 5u, 2u, 4u, false, s));
     }},
    {"cmaes-70", kPopulation, Cmaes},
    {"cmaes-14", 14, Cmaes},
    {"de", kPopulation,
     [](unsigned g, unsigned s) {
       return pagmo::algorithm(pagmo::de(g, .8, .9, 2u, 1e-6, 1e-6, s));
     }},
    {"sade", kPopulation,
     [](unsigned g, unsigned s) {
       return pagmo::algorithm(pagmo::sade(g, 2u, 1u, 1e-6, 1e-6, false, s));
     }},
    {"xnes", kPopulation,
     [](unsigned g, unsigned s) {
       return pagmo::algorithm(pagmo::xnes(g, -1, -1, -1, -1, 1e-6, 1e-6, false, true, s));
     }},
};

// A uniform initial population, then generations of `population` points each until the budget
// is spent: every one of these evaluates one point per individual per generation. pagmo may
// stop earlier on its own tolerances (ftol, xtol). Its population's and its algorithm's
// generators get two seeds drawn from the bench seed.
absl::Status SearchPagmo(const PagmoAlgorithm& a, const CompiledPreset& objective, uint64_t seed,
                         BudgetedEvaluator& evaluator) {
  ga::Stream seeds(seed, 0, 0, ga::Purpose::kCreation);
  const auto population_seed = static_cast<unsigned>(seeds.NextU64());
  const auto algorithm_seed = static_cast<unsigned>(seeds.NextU64());
  const int64_t remaining = std::max<int64_t>(0, evaluator.budget() - a.population);
  const auto generations =
      static_cast<unsigned>(std::max<int64_t>(1, (remaining + a.population - 1) / a.population));
  try {
    pagmo::population population(PagmoProblem(&objective.problem, &evaluator), a.population,
                                 population_seed);
    a.make(generations, algorithm_seed).evolve(population);
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("pagmo ", a.name, ": ", e.what()));
  }
  return absl::OkStatus();
}

// ---- random: `budget` uniform points in the box, drawn as the engine draws island 0's
// generation 0 with the same seed, so its first 70 are ga-1x70's initial population and
// "beats random" measures what the search adds to where it starts.
absl::Status SearchRandom(const CompiledPreset& objective, uint64_t seed,
                          BudgetedEvaluator& evaluator) {
  const ga::Problem& problem = objective.problem;
  const size_t n = static_cast<size_t>(problem.n_genes());
  const size_t points = static_cast<size_t>(evaluator.budget());
  std::vector<double> x(points * n), genomes(points * n);
  ga::Stream creation(seed, 0, 0, ga::Purpose::kCreation);
  for (size_t i = 0; i < points; ++i) {
    ga::UniformCreation(problem.lb(), problem.ub(), creation, absl::MakeSpan(x).subspan(i * n, n));
  }
  problem.DecodeRows(x, absl::MakeSpan(genomes));
  std::vector<ga::Evaluation> out(points);
  return evaluator.Evaluate(genomes, static_cast<int>(n), absl::MakeSpan(out));
}

std::vector<SearchAlgorithm> MakeSearchAlgorithms() {
  std::vector<SearchAlgorithm> all;
  for (const ProjectAlgorithm& a : kProjectAlgorithms) {
    all.push_back(
        {a.name, Family::kPumatune,
         [&a](const CompiledPreset& objective, uint64_t seed, BudgetedEvaluator& evaluator) {
           return SearchEngine(a, objective, seed, evaluator);
         }});
  }
  for (const PagmoAlgorithm& a : kPagmoAlgorithms) {
    all.push_back(
        {a.name, Family::kPagmo,
         [&a](const CompiledPreset& objective, uint64_t seed, BudgetedEvaluator& evaluator) {
           return SearchPagmo(a, objective, seed, evaluator);
         }});
  }
  all.push_back({"random", Family::kRandom, SearchRandom});
  return all;
}

double Seconds(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

}  // namespace

const char* FamilyName(Family family) {
  switch (family) {
    case Family::kPumatune:
      return "pumatune";
    case Family::kPagmo:
      return "pagmo";
    case Family::kRandom:
      return "random";
  }
  return "unknown";
}

const std::vector<SearchAlgorithm>& SearchAlgorithms() {
  static const std::vector<SearchAlgorithm> all = MakeSearchAlgorithms();
  return all;
}

absl::StatusOr<SearchRun> RunSearch(const SearchAlgorithm& algorithm,
                                    const CompiledPreset& objective, int64_t budget, uint64_t seed,
                                    int threads) {
  absl::StatusOr<ga::ThreadPoolEvaluator> simulator =
      ga::ThreadPoolEvaluator::Create(threads, MracFitness(objective.mrac));
  if (!simulator.ok()) return simulator.status();
  BudgetedEvaluator evaluator(*std::move(simulator), budget);
  const double cpu = Seconds(CLOCK_PROCESS_CPUTIME_ID), wall = Seconds(CLOCK_MONOTONIC);
  if (absl::Status s = algorithm.search(objective, seed, evaluator); !s.ok()) return s;
  return SearchRun{evaluator.best(), evaluator.used(), Seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu,
                   Seconds(CLOCK_MONOTONIC) - wall};
}

}  // namespace pumatune::bench
