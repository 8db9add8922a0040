#pragma once
// A server interceptor that records every RPC (method, status code, latency)
// into Metrics, so handlers never do it themselves.

#include <grpcpp/support/server_interceptor.h>

#include "server/metrics.h"

namespace automoma::server {

class MetricsInterceptorFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit MetricsInterceptorFactory(Metrics* metrics) : metrics_(metrics) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;

 private:
  Metrics* metrics_;
};

/// The method label of a call: "/automoma.v1.Planner/Plan" → "Plan"; the
/// health and reflection methods keep their full name; any other path (a
/// client may send any string) → "unknown", so the number of label values,
/// and of series, stays fixed whatever clients send.
std::string ShortMethodName(const char* full_method);

/// grpc::StatusCode → "OK", "INVALID_ARGUMENT", ...
const char* StatusCodeName(int code);

}  // namespace automoma::server
