#include "server/jobs/spec/printable_text.h"

#include <cstdint>

#include "absl/strings/str_format.h"

namespace pumatune::server {

std::string WhyNotPrintable(absl::string_view text, size_t max_bytes) {
  if (text.size() > max_bytes) {
    return absl::StrFormat("must be at most %d bytes, got %d", max_bytes, text.size());
  }
  for (size_t i = 0; i < text.size();) {
    const auto byte = static_cast<uint8_t>(text[i]);
    // RFC 3629: the sequence length from the lead byte, the least code point of that length.
    const int length = byte < 0x80                   ? 1
                       : byte >= 0xc2 && byte < 0xe0 ? 2
                       : byte >= 0xe0 && byte < 0xf0 ? 3
                       : byte >= 0xf0 && byte < 0xf5 ? 4
                                                     : 0;
    if (length == 0 || i + length > text.size()) {
      return absl::StrFormat("must be valid UTF-8, got byte 0x%02x at byte %d", byte, i);
    }
    uint32_t code = length == 1 ? byte : byte & (0x7f >> length);
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<uint8_t>(text[i + k]);
      if ((next & 0xc0) != 0x80) {
        return absl::StrFormat("must be valid UTF-8, got byte 0x%02x at byte %d", next, i + k);
      }
      code = (code << 6) | (next & 0x3f);
    }
    static constexpr uint32_t kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kLeast[length] || code > 0x10ffff || (code >= 0xd800 && code < 0xe000)) {
      return absl::StrFormat("must be valid UTF-8, got an invalid sequence at byte %d", i);
    }
    if (code < 0x20 || (code >= 0x7f && code < 0xa0)) {
      return absl::StrFormat("must be printable text, got control character U+%04X at byte %d",
                             code, i);
    }
    i += length;
  }
  return "";
}

}  // namespace pumatune::server
