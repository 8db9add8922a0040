#pragma once
// The running service: gRPC server (Planner + grpc.health.v1 + reflection),
// the metrics endpoint, and graceful drain.

#include <grpcpp/server.h>
#include <prometheus/exposer.h>

#include <memory>

#include "absl/status/statusor.h"
#include "server/config.h"
#include "server/metrics.h"
#include "server/planner_service.h"

namespace automoma::server {

class PlanningServer {
 public:
  /// Binds both endpoints and starts serving. Errors: a port that cannot be
  /// bound (UNAVAILABLE), an invalid config (INVALID_ARGUMENT).
  static absl::StatusOr<std::unique_ptr<PlanningServer>> Start(const ServerConfig& config);
  ~PlanningServer();

  int grpc_port() const { return grpc_port_; }
  int metrics_port() const { return metrics_port_; }  // 0 when metrics are off
  int worker_threads() const { return core_->worker_threads(); }

  /// Two phases within `grace_s`: first, for min(grace_s, kDrainNoticeS)
  /// and then as long as work calls are in flight (up to grace_s), health
  /// reads NOT_SERVING (and is still answered) while new work calls get
  /// UNAVAILABLE "server is draining"; then gRPC shuts down: what is still
  /// in flight may finish until grace_s, the rest is cancelled. Blocks until
  /// stopped. Idempotent.
  void Drain(double grace_s);
  static constexpr double kDrainNoticeS = 1.0;

 private:
  PlanningServer() = default;

  std::unique_ptr<ServerCore> core_;
  Metrics metrics_;
  std::unique_ptr<PlannerService> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  int grpc_port_ = 0;
  int metrics_port_ = 0;
  bool drained_ = false;
};

}  // namespace automoma::server
