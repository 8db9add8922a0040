#include "server/planner_service.h"

#include "engine/common/version.h"

namespace automoma::server {

std::vector<std::string> PlannerService::ImplementedRpcs() { return {"GetServerInfo"}; }

grpc::ServerUnaryReactor* PlannerService::GetServerInfo(grpc::CallbackServerContext* context,
                                                        const automoma::v1::GetServerInfoRequest*,
                                                        automoma::v1::ServerInfo* response) {
  response->set_version(std::string(kVersion));
  response->set_build_flags(std::string(BuildFlags()));
  response->set_backend("cpu");
  response->set_worker_threads(core_->worker_threads);
  response->set_uptime_s(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - core_->start_time).count());
  response->set_cache_budget_bytes(core_->config.cache_budget_bytes);
  response->set_max_batch_size(core_->config.max_batch_size);
  for (const auto& name : ImplementedRpcs()) response->add_implemented_rpcs(name);
  auto* reactor = context->DefaultReactor();
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

}  // namespace automoma::server
