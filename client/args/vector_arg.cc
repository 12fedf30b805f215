#include "client/args/vector_arg.h"

#include <cmath>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"

namespace pumatune::cli {

absl::StatusOr<robot::Vector6> ParseVector6(absl::string_view flag, absl::string_view text) {
  const absl::string_view stripped = absl::StripAsciiWhitespace(text);
  const std::vector<absl::string_view> elements =
      stripped.empty() ? std::vector<absl::string_view>{} : absl::StrSplit(stripped, ',');
  if (elements.size() != robot::kDof) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: expected %d comma-separated numbers, got %d", flag, robot::kDof, elements.size()));
  }
  robot::Vector6 v;
  for (int i = 0; i < robot::kDof; ++i) {
    const absl::string_view element = absl::StripAsciiWhitespace(elements[i]);
    if (!absl::SimpleAtod(element, &v[i]) || !std::isfinite(v[i])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: element %d is not a finite number ('%s')", flag, i + 1, element));
    }
  }
  return v;
}

}  // namespace pumatune::cli
