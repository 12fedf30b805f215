#include "worker/control/reference_model.h"

#include <cmath>

namespace pumatune::control {

double ReferenceStepResponse(double zeta, double omega, double step, double t) {
  const double root = std::sqrt(1.0 - zeta * zeta);
  const double omega_d = omega * root;
  return step * (1.0 - std::exp(-zeta * omega * t) *
                           (std::cos(omega_d * t) + zeta / root * std::sin(omega_d * t)));
}

}  // namespace pumatune::control
