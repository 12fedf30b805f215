#pragma once

#include "absl/types/span.h"
#include "server/ga/random.h"

namespace pumatune::ga {

// SPEC 5.6, MATLAB gacreationuniform: x_j = lb_j + U[0, 1) * (ub_j - lb_j), in search space.
void UniformCreation(absl::Span<const double> lb, absl::Span<const double> ub, Stream& stream,
                     absl::Span<double> genome);

}  // namespace pumatune::ga
