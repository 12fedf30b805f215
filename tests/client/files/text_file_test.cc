#include "client/files/text_file.h"

#include <fstream>
#include <string>

#include "gtest/gtest.h"

namespace pumatune::cli {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(ReadTextFile, ReturnsTheBytesOfTheFile) {
  const std::string text = std::string("a,b\n1,2\n\0tail", 13);
  const absl::StatusOr<std::string> read = ReadTextFile(Write("text.csv", text), "path");
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(*read, text);
  EXPECT_EQ(*ReadTextFile(Write("empty.csv", ""), "path"), "");
}

TEST(ReadTextFile, ErrorsNameTheRoleThePathAndTheReason) {
  EXPECT_EQ(ReadTextFile("/nonexistent/x.csv", "trajectory").status().message(),
            "trajectory '/nonexistent/x.csv': cannot read (No such file or directory)");
  // An ifstream opens a directory and reads nothing; it must not pass for an empty file.
  const absl::StatusOr<std::string> directory = ReadTextFile(testing::TempDir(), "job file");
  EXPECT_EQ(directory.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(directory.status().message(),
            "job file '" + testing::TempDir() + "': cannot read (a directory)");
  const std::string big = Write("big.json", std::string(kMaxTextFileBytes + 1, ' '));
  EXPECT_EQ(ReadTextFile(big, "job file").status().message(),
            "job file '" + big + "': 16777217 bytes, more than the 16 MiB such a file may have");
}

TEST(ReadJsonFile, ParsesOrNamesTheLineAndColumn) {
  const absl::StatusOr<nlohmann::json> read =
      ReadJsonFile(Write("ok.json", "{\"a\": [1, 2.5]}"), "results file");
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ((*read)["a"][1].get<double>(), 2.5);

  const std::string path = Write("bad.json", "{\"a\": 1,\n \"b\": }");
  const std::string message(ReadJsonFile(path, "gains file").status().message());
  EXPECT_EQ(message.rfind("gains file '" + path + "': malformed JSON: ", 0), 0u) << message;
  EXPECT_NE(message.find("line 2, column"), std::string::npos) << message;
  EXPECT_EQ(ReadJsonFile("/nonexistent/x.json", "gains file").status().message(),
            "gains file '/nonexistent/x.json': cannot read (No such file or directory)");
}

}  // namespace
}  // namespace pumatune::cli
