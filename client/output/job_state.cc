#include "client/output/job_state.h"

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace pumatune::cli {
namespace {

constexpr char kPrefix[] = "JOB_STATE_";

}  // namespace

std::string StateName(v1::JobState state) {
  std::string name = v1::JobState_Name(state);
  if (absl::StartsWith(name, kPrefix)) name.erase(0, sizeof(kPrefix) - 1);
  return name;
}

absl::StatusOr<v1::JobState> ParseState(const std::string& text) {
  std::string name = absl::AsciiStrToUpper(text);
  if (!absl::StartsWith(name, kPrefix)) name = kPrefix + name;
  v1::JobState state = v1::JOB_STATE_UNSPECIFIED;
  if (!v1::JobState_Parse(name, &state) || state == v1::JOB_STATE_UNSPECIFIED) {
    return absl::InvalidArgumentError(
        absl::StrCat("--state: unknown state '", text,
                     "'; expected queued, running, succeeded, failed or "
                     "cancelled"));
  }
  return state;
}

uint32_t TotalGenerations(const v1::JobSpec& spec) { return spec.stopping().generations(); }

}  // namespace pumatune::cli
