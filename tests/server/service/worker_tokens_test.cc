// The per-worker tokens file (--worker-tokens): what it accepts, and each bad line named.
#include "gtest/gtest.h"
#include "server/service/auth.h"

namespace pumatune::server {
namespace {

TEST(WorkerTokensTest, ReadsNameTokenLinesSkippingCommentsAndBlanks) {
  absl::StatusOr<WorkerTokens> tokens =
      WorkerTokens::Parse("# the lab's workers\n\nalice  s3cret-a\n  bob\ts3cret-b  \n", "t");
  ASSERT_TRUE(tokens.ok()) << tokens.status();
  EXPECT_FALSE(tokens->empty());
}

TEST(WorkerTokensTest, ABadLineIsNamedByFileAndNumber) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"alice\n", "--worker-tokens: f:1: expected NAME TOKEN, got 1 fields"},
      {"alice a b\n", "--worker-tokens: f:1: expected NAME TOKEN, got 3 fields"},
      {"alice a\nalice b\n", "--worker-tokens: f:2: name 'alice' given twice"},
      {"alice a\nbob a\n", "--worker-tokens: f:2: a token given twice"},
      {"al\x1b[2Jice a\n", "--worker-tokens: f:1: name: "},
      {"# nobody\n", "--worker-tokens: f names no worker"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const absl::StatusOr<WorkerTokens> tokens = WorkerTokens::Parse(c.text, "f");
    ASSERT_FALSE(tokens.ok());
    EXPECT_EQ(tokens.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(std::string(tokens.status().message()).rfind(c.message, 0), 0u) << tokens.status();
  }
  EXPECT_EQ(WorkerTokens::Load("/nonexistent/tokens").status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace pumatune::server
