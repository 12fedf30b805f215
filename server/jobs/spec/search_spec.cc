#include "server/jobs/spec/search_spec.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/ga/cmaes/cmaes.h"
#include "server/jobs/spec/job_spec.h"
#include "server/jobs/spec/spec_errors.h"

namespace pumatune::server {
namespace {

// Each island's most individuals in one generation, over IPOP's growths of lambda.
int LargestCmaesIsland(const ga::Options& o, int n_genes) {
  double lambda = o.cmaes.lambda > 0 ? o.cmaes.lambda : ga::cmaes::DefaultLambda(n_genes);
  for (int r = 0; r < o.cmaes.max_restarts && lambda <= kMaxPopulation; ++r) {
    lambda = std::ceil(lambda * o.cmaes.population_growth);
  }
  return static_cast<int>(std::min<double>(lambda, kMaxPopulation + 1.0)) + 1;
}

absl::Status Nsga2FromProto(const v1::Nsga2Options& p, ga::Nsga2Options& o) {
  if (p.has_eta_c()) {
    if (!(std::isfinite(p.eta_c()) && p.eta_c() > 0.0)) {
      return Invalid("ga.nsga2.eta_c",
                     absl::StrFormat("must be finite and > 0, got %g", p.eta_c()));
    }
    o.eta_c = p.eta_c();
  }
  if (p.has_eta_m()) {
    if (!(std::isfinite(p.eta_m()) && p.eta_m() > 0.0)) {
      return Invalid("ga.nsga2.eta_m",
                     absl::StrFormat("must be finite and > 0, got %g", p.eta_m()));
    }
    o.eta_m = p.eta_m();
  }
  if (p.has_crossover_probability()) {
    if (absl::Status s =
            CheckRange("ga.nsga2.crossover_probability", p.crossover_probability(), 0, 1);
        !s.ok()) {
      return s;
    }
    o.crossover_probability = p.crossover_probability();
  }
  if (absl::Status s = CheckRange("ga.nsga2.mutation_probability", p.mutation_probability(), 0, 1);
      !s.ok()) {
    return s;
  }
  o.mutation_probability = p.mutation_probability();
  return absl::OkStatus();
}

// ga.algorithms, one per island or none; `any_cmaes` tells whether one is CMA-ES.
absl::Status AlgorithmsFromProto(const v1::GaOptions& ga, ga::Options& o, bool& any_cmaes) {
  if (ga.algorithms_size() != 0 && ga.algorithms_size() != o.islands) {
    return Invalid("ga.algorithms",
                   absl::StrFormat("must be empty (all GA) or name one per island (%d), got %d",
                                   o.islands, ga.algorithms_size()));
  }
  any_cmaes = false;
  o.algorithms.clear();
  for (int k = 0; k < ga.algorithms_size(); ++k) {
    switch (ga.algorithms(k)) {
      case v1::ISLAND_ALGORITHM_UNSPECIFIED:
      case v1::ISLAND_ALGORITHM_GA:
        o.algorithms.push_back(ga::Algorithm::kGa);
        break;
      case v1::ISLAND_ALGORITHM_CMAES:
        o.algorithms.push_back(ga::Algorithm::kCmaes);
        any_cmaes = true;
        break;
      case v1::ISLAND_ALGORITHM_NSGA2:
        o.algorithms.push_back(ga::Algorithm::kNsga2);
        if (o.population_size > kMaxNsga2Population) {
          return Invalid("ga.population_size",
                         absl::StrFormat("must be at most %d with nsga2 islands (survival is "
                                         "quadratic in it), got %d",
                                         kMaxNsga2Population, o.population_size));
        }
        break;
      default:
        return Invalid(absl::StrCat("ga.algorithms[", k, "]"),
                       absl::StrCat("unknown algorithm ", ga.algorithms(k)));
    }
  }
  return absl::OkStatus();
}

absl::Status VerifyFromProto(const v1::GaOptions& ga, ga::Options& o) {
  switch (ga.verify()) {
    case v1::VERIFY_POLICY_UNSPECIFIED:
    case v1::VERIFY_POLICY_ELITES:
      o.verify = ga::VerifyPolicy::kElites;
      break;
    case v1::VERIFY_POLICY_NONE:
      o.verify = ga::VerifyPolicy::kNone;
      break;
    case v1::VERIFY_POLICY_ALL:
      o.verify = ga::VerifyPolicy::kAll;
      break;
    default:
      return Invalid("ga.verify", absl::StrCat("unknown policy ", ga.verify()));
  }
  return absl::OkStatus();
}

absl::Status CmaesFromProto(const v1::GaOptions& ga, ga::Options& o) {
  const v1::CmaesOptions& c = ga.cmaes();
  if (c.lambda() == 1 || c.lambda() > static_cast<uint32_t>(kMaxPopulation)) {
    return Invalid("ga.cmaes.lambda",
                   absl::StrFormat("must be 0 (4 + floor(3 ln n)) or in [2, %d], got %d",
                                   kMaxPopulation, c.lambda()));
  }
  o.cmaes.lambda = static_cast<int>(c.lambda());
  if (c.has_sigma0()) {
    if (!(c.sigma0() > 0.0 && c.sigma0() <= 1.0)) {
      return Invalid("ga.cmaes.sigma0", absl::StrFormat("must be in (0, 1], got %g", c.sigma0()));
    }
    o.cmaes.sigma0 = c.sigma0();
  }
  if (c.has_max_restarts()) {
    if (c.max_restarts() > 30) {
      return Invalid("ga.cmaes.max_restarts",
                     absl::StrFormat("must be at most 30, got %d", c.max_restarts()));
    }
    o.cmaes.max_restarts = static_cast<int>(c.max_restarts());
  }
  if (c.has_population_growth()) {
    if (absl::Status s = CheckRange("ga.cmaes.population_growth", c.population_growth(), 1, 10);
        !s.ok()) {
      return s;
    }
    o.cmaes.population_growth = c.population_growth();
  }
  switch (c.bounds()) {
    case v1::BOUND_HANDLING_UNSPECIFIED:
    case v1::BOUND_HANDLING_REFLECT:
      o.cmaes.repair = ga::cmaes::Repair::kReflect;
      break;
    case v1::BOUND_HANDLING_CLIP:
      o.cmaes.repair = ga::cmaes::Repair::kClip;
      break;
    default:
      return Invalid("ga.cmaes.bounds",
                     absl::StrCat("must be BOUND_HANDLING_REFLECT or BOUND_HANDLING_CLIP, got ",
                                  v1::BoundHandling_Name(c.bounds())));
  }
  return absl::OkStatus();
}

absl::Status PolishFromProto(const v1::GaOptions& ga, ga::Options& o) {
  const v1::PolishOptions& polish = ga.polish();
  if (absl::Status s = CheckRange("ga.polish.budget_fraction", polish.budget_fraction(), 0, 1);
      !s.ok()) {
    return s;
  }
  o.polish.budget_fraction = polish.budget_fraction();
  if (polish.has_initial_mesh()) {
    if (!(polish.initial_mesh() > 0.0 && polish.initial_mesh() <= 1.0)) {
      return Invalid("ga.polish.initial_mesh",
                     absl::StrFormat("must be in (0, 1], got %g", polish.initial_mesh()));
    }
    o.polish.initial_mesh = polish.initial_mesh();
  }
  if (polish.has_mesh_tolerance()) {
    const double initial = o.polish.initial_mesh > 0.0 ? o.polish.initial_mesh : 0.1;
    if (absl::Status s =
            CheckRange("ga.polish.mesh_tolerance", polish.mesh_tolerance(), 0x1p-52, initial);
        !s.ok()) {
      return s;
    }
    o.polish.mesh_tolerance = polish.mesh_tolerance();
  }
  o.polish.combined_search = polish.combined_search();
  return absl::OkStatus();
}

// The CMA-ES islands' largest lambda after IPOP's growths, within the limits.
absl::Status CheckCmaesSizes(const ga::Options& o, int n_genes) {
  const int largest = LargestCmaesIsland(o, n_genes);
  if (largest > kMaxPopulation + 1) {
    return Invalid(
        "ga.cmaes",
        absl::StrFormat("lambda after max_restarts growths must be at most %d", kMaxPopulation));
  }
  const int64_t total = static_cast<int64_t>(o.islands) * std::max(largest, o.population_size);
  if (total > kMaxCandidatesPerGeneration) {
    return Invalid("ga.cmaes",
                   absl::StrFormat("islands × the largest island (%d after IPOP's growths of "
                                   "lambda) must be at most %d, got %d",
                                   largest, kMaxCandidatesPerGeneration, total));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status SearchOptionsFromProto(const v1::GaOptions& ga, int n_genes, ga::Options& o) {
  bool any_cmaes = false;
  for (absl::Status s :
       {AlgorithmsFromProto(ga, o, any_cmaes), VerifyFromProto(ga, o), CmaesFromProto(ga, o),
        Nsga2FromProto(ga.nsga2(), o.multi_objective.nsga2), PolishFromProto(ga, o)}) {
    if (!s.ok()) return s;
  }
  return any_cmaes ? CheckCmaesSizes(o, n_genes) : absl::OkStatus();
}

}  // namespace pumatune::server
