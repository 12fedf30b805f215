#include "client/output/text_table.h"

#include <gtest/gtest.h>

namespace pumatune::cli {
namespace {

TEST(TextTable, AlignsColumnsCountingUtf8Characters) {
  TextTable table({"joint", "tau (N·m)"});
  table.AddRow({"1", "-36.986"});
  table.AddRow({"22", "0"});
  EXPECT_EQ(table.Format(),
            "joint  tau (N·m)\n"
            "1        -36.986\n"
            "22             0\n");
}

TEST(FormatNumber, SixSignificantDigitsAndNoNegativeZero) {
  EXPECT_EQ(FormatNumber(-36.98580915), "-36.9858");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(1.5e-7), "1.5e-07");
}

}  // namespace
}  // namespace pumatune::cli
