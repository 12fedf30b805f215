#include "server/service/auth.h"

namespace pumatune::server {
namespace {

// Compares every byte whatever the first difference, so that timing tells nothing of the token.
bool ConstantTimeEquals(grpc::string_ref a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < b.size(); ++i) {
    diff |= static_cast<unsigned char>(b[i]) ^
            static_cast<unsigned char>(i < a.size() ? a.data()[i] : 0);
  }
  return diff == 0;
}

}  // namespace

grpc::Status TokenCheck::Check(const grpc::ServerContext& context) const {
  if (expected_.empty()) return grpc::Status::OK;
  const auto& metadata = context.client_metadata();
  auto it = metadata.find("authorization");
  if (it == metadata.end()) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "missing authorization token");
  }
  if (!ConstantTimeEquals(it->second, expected_)) {
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "wrong authorization token");
  }
  return grpc::Status::OK;
}

}  // namespace pumatune::server
