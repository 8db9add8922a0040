#include "client/client.h"

namespace automoma {

absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

Client::Client(ClientOptions options) : options_(std::move(options)) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(options_.max_message_bytes);
  args.SetMaxSendMessageSize(options_.max_message_bytes);
  channel_ = grpc::CreateCustomChannel(options_.address, grpc::InsecureChannelCredentials(), args);
  planner_ = v1::Planner::NewStub(channel_);
  health_ = grpc::health::v1::Health::NewStub(channel_);
}

absl::StatusOr<v1::ServerInfo> Client::GetServerInfo() {
  return Call(*planner_, &v1::Planner::Stub::GetServerInfo, v1::GetServerInfoRequest());
}

absl::StatusOr<HealthState> Client::CheckHealth(const std::string& service) {
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  auto response = Call(*health_, &grpc::health::v1::Health::Stub::Check, request);
  if (!response.ok()) {
    if (response.status().code() == absl::StatusCode::kNotFound) return HealthState::kServiceUnknown;
    return response.status();
  }
  return response->status() == grpc::health::v1::HealthCheckResponse::SERVING ? HealthState::kServing
                                                                               : HealthState::kNotServing;
}

}  // namespace automoma
