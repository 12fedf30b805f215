#include "client/rpc/connection.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "client/cli.h"

namespace pumatune::cli {
namespace {

constexpr char kAddress[] = "127.0.0.1:50051";

int ExitOf(grpc::StatusCode code, const std::string& message = "") {
  return ExitCode(StatusFromGrpc(grpc::Status(code, message), kAddress, true, "7"));
}

TEST(StatusFromGrpc, OkIsOk) {
  EXPECT_TRUE(StatusFromGrpc(grpc::Status::OK, kAddress, false).ok());
}

TEST(StatusFromGrpc, InvalidArgumentIsBadInputWithTheServersMessage) {
  const absl::Status status = StatusFromGrpc(
      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "ga.islands: at most 64, got 65"), kAddress,
      false);
  EXPECT_EQ(ExitCode(status), kExitUsage);
  EXPECT_EQ(status.message(), "ga.islands: at most 64, got 65");
}

TEST(StatusFromGrpc, EveryOtherCodeIsAFailure) {
  for (grpc::StatusCode code :
       {grpc::StatusCode::UNAVAILABLE, grpc::StatusCode::UNAUTHENTICATED,
        grpc::StatusCode::PERMISSION_DENIED, grpc::StatusCode::NOT_FOUND,
        grpc::StatusCode::DEADLINE_EXCEEDED, grpc::StatusCode::INTERNAL, grpc::StatusCode::UNKNOWN,
        grpc::StatusCode::FAILED_PRECONDITION, grpc::StatusCode::RESOURCE_EXHAUSTED,
        grpc::StatusCode::CANCELLED}) {
    EXPECT_EQ(ExitOf(code, "x"), kExitFailure) << code;
  }
}

TEST(StatusFromGrpc, MessagesSayWhatWentWrong) {
  EXPECT_EQ(
      StatusFromGrpc(grpc::Status(grpc::StatusCode::UNAVAILABLE, ""), kAddress, false).message(),
      "cannot reach the coordinator at 127.0.0.1:50051");
  EXPECT_EQ(
      StatusFromGrpc(grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "bad token"), kAddress, true)
          .message(),
      "the coordinator refused the token (bad token)");
  EXPECT_EQ(StatusFromGrpc(grpc::Status(grpc::StatusCode::UNAUTHENTICATED, ""), kAddress, false)
                .message(),
            "the coordinator requires a token (--token or PUMATUNE_TOKEN)");
  EXPECT_EQ(
      StatusFromGrpc(grpc::Status(grpc::StatusCode::NOT_FOUND, "no job 12"), kAddress, true, "12")
          .message(),
      "no job '12'");
  EXPECT_NE(StatusFromGrpc(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, ""), kAddress, true)
                .message()
                .find("did not answer in time"),
            absl::string_view::npos);
}

TEST(StatusFromGrpc, FailedPreconditionIsTheServersMessage) {
  EXPECT_EQ(StatusFromGrpc(grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                                        "job 2 has no committed generation yet"),
                           kAddress, false, "2")
                .message(),
            "job 2 has no committed generation yet");
}

TEST(Connection, UnreadableCaFileIsBadInputNamingTheFlag) {
  ConnectionOptions options;
  options.tls_ca = "/nonexistent/ca.pem";
  const absl::StatusOr<Connection> connection = Connection::Open(options);
  EXPECT_EQ(connection.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(connection.status().message(), "--tls-ca: cannot read '/nonexistent/ca.pem'");
}

TEST(Connection, TheTokenMayComeFromTheFirstLineOfAFile) {
  const std::string path = ::testing::TempDir() + "/connection_test_token";
  std::ofstream(path) << "s3cret\nsecond line\n";
  ConnectionOptions options;
  options.token_file = path;
  const absl::StatusOr<Connection> connection = Connection::Open(options);
  ASSERT_TRUE(connection.ok()) << connection.status();
  EXPECT_EQ(connection->token(), "s3cret");

  options.token = "other";
  EXPECT_EQ(Connection::Open(options).status().message(),
            "--token and --token-file: give one or neither");
  options.token = "";
  std::ofstream(path) << "";
  EXPECT_EQ(Connection::Open(options).status().code(), absl::StatusCode::kInvalidArgument);
  options.token_file = "/nonexistent/token";
  EXPECT_EQ(Connection::Open(options).status().message(),
            "--token-file: cannot read a token from the first line of '/nonexistent/token'");
}

TEST(Connection, UnaryCallsHaveADeadlineAndStreamsNone) {
  const absl::StatusOr<Connection> connection = Connection::Open({});
  ASSERT_TRUE(connection.ok());
  EXPECT_EQ(connection->address(), kAddress);
  const auto before = std::chrono::system_clock::now();
  const auto unary = connection->UnaryContext();
  EXPECT_GE(unary->deadline(), before + kUnaryDeadline);
  EXPECT_LE(unary->deadline(), std::chrono::system_clock::now() + kUnaryDeadline);
  EXPECT_EQ(connection->StreamContext()->deadline(), std::chrono::system_clock::time_point::max());
}

}  // namespace
}  // namespace pumatune::cli
