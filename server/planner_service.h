#pragma once
// gRPC handlers of automoma.v1.Planner (callback API). Handlers only translate
// between wire and domain types and call the ServerCore; RPCs whose engine
// part has not landed keep the generated UNIMPLEMENTED answer.

#include <chrono>
#include <string>
#include <vector>

#include "automoma/v1/planner.grpc.pb.h"
#include "server/config.h"

namespace automoma::server {

/// State shared by all handlers (config, start time; caches later).
struct ServerCore {
  ServerConfig config;
  int worker_threads = 1;  // resolved from config (0 → hardware concurrency)
  std::chrono::steady_clock::time_point start_time = std::chrono::steady_clock::now();
};

class PlannerService final : public automoma::v1::Planner::CallbackService {
 public:
  explicit PlannerService(ServerCore* core) : core_(core) {}

  grpc::ServerUnaryReactor* GetServerInfo(grpc::CallbackServerContext* context,
                                          const automoma::v1::GetServerInfoRequest* request,
                                          automoma::v1::ServerInfo* response) override;

  /// Method names answered by this build (the rest answer UNIMPLEMENTED).
  static std::vector<std::string> ImplementedRpcs();

 private:
  ServerCore* core_;
};

}  // namespace automoma::server
