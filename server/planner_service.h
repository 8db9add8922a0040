#pragma once
// gRPC handlers of automoma.v1.Planner (callback API). Handlers only translate
// between wire and domain types (wire_conversion.h) and call the ServerCore;
// statuses are converted once (status_conversion.h) and metrics are recorded
// by the interceptor.

#include <string>
#include <vector>

#include "automoma/v1/planner.grpc.pb.h"
#include "server/metrics.h"
#include "server/server_core.h"

namespace automoma::server {

class PlannerService final : public automoma::v1::Planner::CallbackService {
 public:
  /// `metrics` (may be null) receives per-item outcomes.
  PlannerService(ServerCore* core, Metrics* metrics) : core_(core), metrics_(metrics) {}

  using Context = grpc::CallbackServerContext;
  using Reactor = grpc::ServerUnaryReactor;

  Reactor* GetServerInfo(Context*, const v1::GetServerInfoRequest*, v1::ServerInfo*) override;
  Reactor* LoadRobot(Context*, const v1::LoadRobotRequest*, v1::LoadRobotResponse*) override;
  Reactor* LoadObject(Context*, const v1::LoadObjectRequest*, v1::LoadObjectResponse*) override;
  Reactor* LoadScene(Context*, const v1::LoadSceneRequest*, v1::LoadSceneResponse*) override;
  Reactor* BuildVkc(Context*, const v1::BuildVkcRequest*, v1::BuildVkcResponse*) override;
  Reactor* ForwardKinematics(Context*, const v1::ForwardKinematicsRequest*,
                             v1::ForwardKinematicsResponse*) override;
  Reactor* SolveIk(Context*, const v1::SolveIkRequest*, v1::SolveIkResponse*) override;
  Reactor* Plan(Context*, const v1::PlanRequest*, v1::PlanResponse*) override;
  Reactor* Validate(Context*, const v1::ValidateRequest*, v1::ValidateResponse*) override;
  /// Streams progress after every unit and a final message (finished =
  /// true, output files); a client cancel stops the job after the current
  /// unit (the manifest stays consistent; resume continues it).
  grpc::ServerWriteReactor<v1::DatasetProgress>* GenerateDataset(
      Context*, const v1::GenerateDatasetRequest*) override;
  Reactor* ListCache(Context*, const v1::ListCacheRequest*, v1::ListCacheResponse*) override;
  Reactor* Evict(Context*, const v1::EvictRequest*, v1::EvictResponse*) override;

  /// Method names answered by this build (GetServerInfo.implemented_rpcs).
  static std::vector<std::string> ImplementedRpcs();

 private:
  ServerCore* core_;
  Metrics* metrics_;
};

}  // namespace automoma::server
