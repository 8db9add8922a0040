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

  /// Health → NOT_SERVING, stop accepting new calls, let in-flight calls finish
  /// for up to `grace_s`, then cancel the rest. Idempotent.
  void Drain(double grace_s);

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
