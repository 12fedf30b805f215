// WhyNotPrintable: printable UTF-8 passes, control characters and malformed UTF-8 are named.
#include "server/jobs/spec/printable_text.h"

#include <gtest/gtest.h>

namespace pumatune::server {
namespace {

TEST(PrintableText, PrintableUtf8Passes) {
  EXPECT_EQ(WhyNotPrintable("PUMA 560 – Kp ≤ 1e4 🤖", 200), "");
  EXPECT_EQ(WhyNotPrintable("", 200), "");
}

TEST(PrintableText, ControlCharactersAndBadUtf8AreNamed) {
  EXPECT_EQ(WhyNotPrintable("a\x1b[2J", 200),
            "must be printable text, got control character U+001B at byte 1");
  EXPECT_EQ(WhyNotPrintable("\xc2\x85", 200),  // NEL, a C1 control
            "must be printable text, got control character U+0085 at byte 0");
  EXPECT_EQ(WhyNotPrintable("x\x7f", 200),
            "must be printable text, got control character U+007F at byte 1");
  EXPECT_EQ(WhyNotPrintable("\xff", 200), "must be valid UTF-8, got byte 0xff at byte 0");
  EXPECT_EQ(WhyNotPrintable("\xc0\xaf", 200), "must be valid UTF-8, got byte 0xc0 at byte 0");
  EXPECT_EQ(WhyNotPrintable("\xe0\x80\xaf", 200),  // overlong
            "must be valid UTF-8, got an invalid sequence at byte 0");
  EXPECT_EQ(WhyNotPrintable("\xed\xa0\x80", 200),  // a surrogate
            "must be valid UTF-8, got an invalid sequence at byte 0");
  EXPECT_EQ(WhyNotPrintable("ab\xe2\x82", 200), "must be valid UTF-8, got byte 0xe2 at byte 2");
  EXPECT_EQ(WhyNotPrintable(std::string(201, 'n'), 200), "must be at most 200 bytes, got 201");
}

}  // namespace
}  // namespace pumatune::server
