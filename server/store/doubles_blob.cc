#include "server/store/doubles_blob.h"

#include <bit>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace pumatune::store {

static_assert(std::endian::native == std::endian::little, "the blob layout is the host's");
static_assert(sizeof(double) == 8);

std::string EncodeDoubles(absl::Span<const double> values) {
  std::string blob(values.size() * sizeof(double), '\0');
  if (!values.empty()) std::memcpy(blob.data(), values.data(), blob.size());
  return blob;
}

absl::StatusOr<std::vector<double>> DecodeDoubles(absl::string_view blob) {
  if (blob.size() % sizeof(double) != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("a blob of doubles has a multiple of 8 bytes, got ", blob.size()));
  }
  std::vector<double> values(blob.size() / sizeof(double));
  if (!values.empty()) std::memcpy(values.data(), blob.data(), blob.size());
  return values;
}

}  // namespace pumatune::store
