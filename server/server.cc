#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/server_builder.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "server/auth_credentials.h"
#include "server/logging.h"
#include "server/metrics_interceptor.h"

namespace automoma::server {
namespace {

// TLS and bearer tokens of the gRPC port (auth_credentials.h), with their
// warnings logged.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakePortCredentials(
    const ServerConfig& config, Metrics* metrics) {
  std::shared_ptr<const AuthPolicy> policy;
  if (config.auth.enabled()) {
    std::vector<std::string> warnings;
    AUTOMOMA_ASSIGN_OR_RETURN(AuthPolicy loaded, AuthPolicy::Load(config.auth, &warnings));
    for (const std::string& warning : warnings) Log(LogLevel::kWarning, warning);
    if (!config.tls.enabled() && !IsLoopbackAddress(config.listen_address)) {
      Log(LogLevel::kWarning, "bearer tokens cross the network in plaintext (no TLS)",
          {{"address", config.listen_address}});
    }
    policy = std::make_shared<const AuthPolicy>(std::move(loaded));
  }
  return MakeServerCredentials(config.tls, std::move(policy), [metrics](const absl::Status& s) {
    metrics->RecordAuthRejection(StatusCodeName(static_cast<int>(s.code())));
  });
}

}  // namespace

absl::StatusOr<std::unique_ptr<PlanningServer>> PlanningServer::Start(const ServerConfig& config) {
  AUTOMOMA_RETURN_IF_ERROR(ValidateServerConfig(config));
  std::unique_ptr<PlanningServer> self(new PlanningServer());
  self->core_ = std::make_unique<ServerCore>(
      config, CoreObservers{.ik = self->metrics_.MakeBatcherObserver("SolveIk"),
                            .plan = self->metrics_.MakeBatcherObserver("Plan"),
                            .motion = self->metrics_.MakeBatcherObserver("PlanMotion")});
  self->service_ = std::make_unique<PlannerService>(self->core_.get(), &self->metrics_);
  ServerCore* core = self->core_.get();
  self->metrics_.SetCacheProvider([core] {
    std::vector<Metrics::CacheReading> readings;
    for (const auto& view : core->ListCache("")) readings.push_back({view.kind, view.stats});
    return readings;
  });

  if (!config.metrics_address.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(self->exposer_,
                              StartMetricsEndpoint(config.metrics_address, self->metrics_));
    const auto ports = self->exposer_->GetListeningPorts();
    self->metrics_port_ = ports.empty() ? 0 : ports.front();
  }

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  AUTOMOMA_ASSIGN_OR_RETURN(const auto credentials, MakePortCredentials(config, &self->metrics_));
  builder.AddListeningPort(config.listen_address, credentials, &self->grpc_port_);
  builder.RegisterService(self->service_.get());
  // gRPC sets SO_REUSEPORT by default, which would let two servers share a
  // port silently; a taken port must be a start-up error instead.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(config.max_message_bytes);
  builder.SetMaxSendMessageSize(config.max_message_bytes);
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<MetricsInterceptorFactory>(&self->metrics_));
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  self->server_ = builder.BuildAndStart();
  if (!self->server_ || self->grpc_port_ == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on '", config.listen_address,
                                               "' (address in use or not local?)"));
  }
  self->server_->GetHealthCheckService()->SetServingStatus(true);
  self->server_->GetHealthCheckService()->SetServingStatus("automoma.v1.Planner", true);
  return self;
}

void PlanningServer::Drain(double grace_s) {
  if (drained_) return;
  drained_ = true;
  // Phase 1: health says NOT_SERVING while the server still answers it, so
  // load balancers and `grpc_health_probe` see the drain instead of a
  // refused connection; new work calls get UNAVAILABLE "server is
  // draining" (a retryable code: the client goes elsewhere); calls in
  // flight go on. Once Shutdown starts, gRPC refuses every new call, the
  // health check included (it would read UNAVAILABLE, not NOT_SERVING).
  server_->GetHealthCheckService()->SetServingStatus(false);
  service_->StartDraining();
  const double notice_s = std::min(grace_s, kDrainNoticeS);
  Log(LogLevel::kInfo, "draining",
      {{"grace_s", absl::StrCat(grace_s)}, {"notice_s", absl::StrCat(notice_s)}});
  const auto start = std::chrono::system_clock::now();
  const auto deadline = start + std::chrono::milliseconds(static_cast<int64_t>(grace_s * 1000));
  std::this_thread::sleep_until(start +
                                std::chrono::milliseconds(static_cast<int64_t>(notice_s * 1000)));
  // ... and on while work calls are in flight (they finish under the same
  // answers), up to the grace deadline.
  while (service_->active_calls() > 0 && std::chrono::system_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // Phase 2: gRPC refuses new calls; what is left may finish until the
  // deadline, then is cancelled.
  server_->Shutdown(deadline);
  server_->Wait();
  Log(LogLevel::kInfo, "stopped");
}

PlanningServer::~PlanningServer() {
  if (server_) Drain(0.0);
}

}  // namespace automoma::server
