#pragma once
// The one place where engine statuses become wire statuses. absl and gRPC
// share code numbering, so the conversion keeps the code and the message.

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace automoma::server {

inline grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

}  // namespace automoma::server
