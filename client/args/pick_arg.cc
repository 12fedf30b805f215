#include "client/args/pick_arg.h"

#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"

namespace pumatune::cli {

absl::Status ParsePick(const std::string& text, v1::GetParetoFrontRequest& request) {
  request.clear_pick_weights();
  if (text == "knee") return absl::OkStatus();
  for (absl::string_view part : absl::StrSplit(text, ',')) {
    double w = 0;
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(part), &w) || !std::isfinite(w) || w < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("--pick: expected knee or comma-separated weights >= 0, got '", text, "'"));
    }
    request.add_pick_weights(w);
  }
  return absl::OkStatus();
}

}  // namespace pumatune::cli
