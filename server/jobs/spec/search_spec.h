// The search algorithms of a JobSpec's GaOptions (islands' algorithms, CMA-ES and NSGA-II options
// and the hybrid polish), checked and mapped onto ga::Options.
#pragma once

#include "absl/status/status.h"
#include "pumatune/v1/ga.pb.h"
#include "server/ga/options.h"

namespace pumatune::server {

// The largest NSGA-II island: its survival's pruning is quadratic in the population.
inline constexpr int kMaxNsga2Population = 1000;

// Sets options.algorithms, options.cmaes, options.multi_objective.nsga2 and options.polish from
// `ga`; options.islands and population_size are already set. INVALID_ARGUMENT naming the field
// ("spec.ga.cmaes.lambda: ...").
absl::Status SearchOptionsFromProto(const v1::GaOptions& ga, int n_genes, ga::Options& options);

}  // namespace pumatune::server
