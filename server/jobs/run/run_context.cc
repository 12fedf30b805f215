#include "server/jobs/run/run_context.h"

#include "absl/strings/str_cat.h"

namespace pumatune::server {

absl::Status WithContext(absl::string_view context, const absl::Status& status) {
  absl::Status with_context(status.code(), absl::StrCat(context, status.message()));
  status.ForEachPayload([&](absl::string_view type_url, const absl::Cord& payload) {
    with_context.SetPayload(type_url, payload);
  });
  return with_context;
}

}  // namespace pumatune::server
