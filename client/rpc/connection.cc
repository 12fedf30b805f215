#include "client/rpc/connection.h"

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"

namespace pumatune::cli {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("--tls-ca: cannot read '", path, "'"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

absl::StatusCode FromGrpcCode(grpc::StatusCode code) {
  // gRPC and Abseil share the canonical code numbers.
  return static_cast<absl::StatusCode>(static_cast<int>(code));
}

std::string Detail(const grpc::Status& status) {
  return status.error_message().empty() ? "" : absl::StrCat(" (", status.error_message(), ")");
}

}  // namespace

void AddConnectionFlags(CLI::App& command, ConnectionOptions& options) {
  command.add_option("--addr", options.address, "Coordinator HOST:PORT")
      ->envname("PUMATUNE_ADDR")
      ->capture_default_str();
  command.add_option("--token", options.token, "Shared token, sent as `authorization: Bearer`")
      ->envname("PUMATUNE_TOKEN");
  command
      .add_option("--token-file", options.token_file,
                  "File whose first line is the token (a Docker secret), instead of --token")
      ->envname("PUMATUNE_TOKEN_FILE");
  command.add_option("--tls-ca", options.tls_ca, "Use TLS, trusting the CA in this PEM file");
}

absl::StatusOr<Connection> Connection::Open(const ConnectionOptions& given) {
  ConnectionOptions options = given;
  if (!options.token_file.empty()) {
    if (!options.token.empty()) {
      return absl::InvalidArgumentError("--token and --token-file: give one or neither");
    }
    std::ifstream in(options.token_file);
    if (!in || !std::getline(in, options.token) || options.token.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--token-file: cannot read a token from the first line of '", options.token_file, "'"));
    }
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!options.tls_ca.empty()) {
    const absl::StatusOr<std::string> pem = ReadPem(options.tls_ca);
    if (!pem.ok()) return pem.status();
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = *pem;
    credentials = grpc::SslCredentials(ssl);
  }
  return Connection(options, grpc::CreateChannel(options.address, credentials));
}

std::unique_ptr<grpc::ClientContext> Connection::StreamContext() const {
  auto context = std::make_unique<grpc::ClientContext>();
  // Metadata rather than call credentials, which gRPC 1.51 drops on insecure channels.
  if (!options_.token.empty()) context->AddMetadata("authorization", "Bearer " + options_.token);
  return context;
}

std::unique_ptr<grpc::ClientContext> Connection::UnaryContext() const {
  std::unique_ptr<grpc::ClientContext> context = StreamContext();
  context->set_deadline(std::chrono::system_clock::now() + kUnaryDeadline);
  return context;
}

absl::Status Connection::Error(const absl::Status& status, const std::string& job) const {
  const grpc::Status call(static_cast<grpc::StatusCode>(static_cast<int>(status.code())),
                          std::string(status.message()));
  return StatusFromGrpc(call, options_.address, !options_.token.empty(), job);
}

absl::Status StatusFromGrpc(const grpc::Status& status, const std::string& address, bool has_token,
                            const std::string& job) {
  const absl::StatusCode code = FromGrpcCode(status.error_code());
  switch (status.error_code()) {
    case grpc::StatusCode::OK:
      return absl::OkStatus();
    case grpc::StatusCode::INVALID_ARGUMENT:
      return absl::InvalidArgumentError(status.error_message());
    case grpc::StatusCode::UNAVAILABLE:
      return absl::Status(
          code, absl::StrCat("cannot reach the coordinator at ", address, Detail(status)));
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return absl::Status(code, absl::StrCat("the coordinator at ", address,
                                             " did not answer in time", Detail(status)));
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return absl::Status(
          code, has_token ? absl::StrCat("the coordinator refused the token", Detail(status))
                          : absl::StrCat("the coordinator requires a token (--token or "
                                         "PUMATUNE_TOKEN)",
                                         Detail(status)));
    case grpc::StatusCode::NOT_FOUND:
      // The coordinator's message says what was not found; the job id is ours to name.
      if (!job.empty()) return absl::Status(code, absl::StrCat("no job '", job, "'"));
      return absl::Status(code, status.error_message());
    case grpc::StatusCode::FAILED_PRECONDITION:  // e.g. no committed generation yet
      return absl::Status(code, status.error_message());
    default:
      return absl::Status(
          code, absl::StrCat("the coordinator failed the call: ", status.error_message()));
  }
}

}  // namespace pumatune::cli
