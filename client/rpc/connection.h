// The client's connection to the coordinator (SPEC 7 Security, SPEC 8): the address and token from
// flags or PUMATUNE_ADDR / PUMATUNE_TOKEN, an optional TLS channel, a deadline on every unary call,
// and gRPC errors as statuses whose codes give the CLI's exit codes.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace pumatune::cli {

inline constexpr char kDefaultAddress[] = "127.0.0.1:50051";
inline constexpr std::chrono::seconds kUnaryDeadline{10};

struct ConnectionOptions {
  std::string address = kDefaultAddress;
  std::string token;       // Empty: no authorization metadata.
  std::string token_file;  // Its first line is the token (a Docker secret); empty: none.
  std::string tls_ca;      // PEM file of the CA; empty: an insecure channel.
};

// Adds --addr (PUMATUNE_ADDR), --token (PUMATUNE_TOKEN), --token-file (PUMATUNE_TOKEN_FILE) and
// --tls-ca to `command`.
void AddConnectionFlags(CLI::App& command, ConnectionOptions& options);

class Connection {
 public:
  // The channel is created lazily by gRPC: an unreachable address shows as UNAVAILABLE on the
  // first call. INVALID_ARGUMENT if the --tls-ca file cannot be read, if both a token and a
  // token file are given, or if the token file has no token on its first line.
  static absl::StatusOr<Connection> Open(const ConnectionOptions& options);

  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }
  const std::string& address() const { return options_.address; }
  // What every call carries as "authorization: Bearer TOKEN" (from --token or --token-file).
  const std::string& token() const { return options_.token; }

  // A context with the token's metadata and, for a unary call, a deadline of kUnaryDeadline.
  std::unique_ptr<grpc::ClientContext> UnaryContext() const;
  // A context with the token's metadata and no deadline, for a stream that lasts as long as a
  // job; cancel it with TryCancel().
  std::unique_ptr<grpc::ClientContext> StreamContext() const;

  // A failed call's status for the user (`status` as CoordinatorClient returns it: the gRPC code
  // and the server's message), as StatusFromGrpc with this connection's address and token.
  absl::Status Error(const absl::Status& status, const std::string& job = "") const;

 private:
  Connection(ConnectionOptions options, std::shared_ptr<grpc::Channel> channel)
      : options_(std::move(options)), channel_(std::move(channel)) {}

  ConnectionOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
};

// A failed call's status for the user. INVALID_ARGUMENT keeps the server's message, which names
// the field (exit code 2); every other code is a failure (exit code 1) with a message saying what
// went wrong: "cannot reach the coordinator at ADDR", "the coordinator refused the token",
// "no job 'JOB'" (for NOT_FOUND when `job` is given), and so on, followed by the server's message
// in parentheses when it has one.
absl::Status StatusFromGrpc(const grpc::Status& status, const std::string& address, bool has_token,
                            const std::string& job = "");

}  // namespace pumatune::cli
