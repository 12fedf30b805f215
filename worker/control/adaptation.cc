#include "worker/control/adaptation.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace pumatune::control {

absl::Status ValidateAdaptationOptions(const AdaptationOptions& options) {
  if (!(options.sigma >= 0 && options.sigma <= kMaxSigma)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("sigma: must be in [0, %g] 1/s, got %g", kMaxSigma, options.sigma));
  }
  for (int k = 0; k < kGainCount; ++k) {
    if (std::isnan(options.lo[k]) || std::isnan(options.hi[k]) || options.lo[k] > options.hi[k]) {
      return absl::InvalidArgumentError(
          absl::StrFormat("lo[%s]: the box [%g, %g] must have lo <= hi", kGainNames[k],
                          options.lo[k], options.hi[k]));
    }
  }
  return absl::OkStatus();
}

std::string AdaptationName(const AdaptationOptions& options) {
  std::vector<std::string> parts;
  if (options.sigma > 0) parts.push_back(absl::StrFormat("sigma %g/s", options.sigma));
  if (options.project) parts.push_back("projection");
  if (options.freeze_on_saturation) parts.push_back("anti-windup");
  return parts.empty() ? "eq. 26" : absl::StrJoin(parts, ", ");
}

}  // namespace pumatune::control
