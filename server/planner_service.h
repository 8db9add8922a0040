#pragma once
// gRPC handlers of automoma.v1.Planner (callback API). Handlers only translate
// between wire and domain types (wire_conversion.h) and call the ServerCore;
// statuses are converted once (status_conversion.h) and metrics are recorded
// by the interceptor.

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "automoma/v1/planner.grpc.pb.h"
#include "server/metrics.h"
#include "server/server_core.h"

namespace automoma::server {

class PlannerService final : public automoma::v1::Planner::CallbackService {
 public:
  /// `metrics` (may be null) receives per-item outcomes.
  PlannerService(ServerCore* core, Metrics* metrics);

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
  Reactor* PlanMotion(Context*, const v1::PlanMotionRequest*, v1::PlanResponse*) override;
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

  /// Drain's first phase: from now on new work calls (loads, FK, IK, Plan,
  /// Validate, GenerateDataset) answer UNAVAILABLE "server is draining",
  /// while calls in flight go on and GetServerInfo/ListCache/Evict and the
  /// health service still answer.
  void StartDraining() { draining_ = true; }
  /// Unbatched calls running now (tests, metrics).
  int inflight_calls() const { return inflight_.load(); }
  /// Work calls not finished yet, batched ones (queued or solving) and
  /// dataset streams included: Drain keeps serving until they are done.
  int active_calls() const { return active_.load(); }

 private:
  // A slot among max_inflight_calls, held while a work call's handler runs
  // (for SolveIk and Plan: until the call is queued; the batcher's queue
  // bounds the rest).
  class Admission {
   public:
    explicit Admission(PlannerService* service) : service_(service) {}
    Admission(Admission&& other) noexcept;
    Admission& operator=(Admission&&) = delete;
    ~Admission();

   private:
    PlannerService* service_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  };
  /// A slot, or UNAVAILABLE with a retry hint: "server is draining", or
  /// "server overloaded: N calls in flight (max_inflight_calls = M)".
  absl::StatusOr<Admission> Admit(const char* rpc);
  /// Counts a work call in active_calls() until the token's last copy goes.
  std::shared_ptr<void> TrackCall();

  ServerCore* core_;
  Metrics* metrics_;
  const int max_inflight_;
  std::atomic<bool> draining_{false};
  std::atomic<int> inflight_{0};
  std::atomic<int> active_{0};
  std::atomic<int64_t> call_us_{0};  // moving average of admitted calls' duration
};

}  // namespace automoma::server
