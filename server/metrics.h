#pragma once
// Prometheus metrics of the service (text format on /metrics via prometheus-cpp).
// One place records every RPC: the interceptor in metrics_interceptor.h.

#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/family.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <chrono>
#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace automoma::server {

class Metrics {
 public:
  Metrics();

  /// Counts one finished RPC: automoma_rpc_requests_total{method,code} and
  /// automoma_rpc_latency_seconds{method}. `method` is the short name ("Plan").
  void RecordRpc(const std::string& method, const std::string& code, double latency_s);

  const std::shared_ptr<prometheus::Registry>& registry() const { return registry_; }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>& requests_;
  prometheus::Family<prometheus::Histogram>& latency_;
  std::chrono::steady_clock::time_point start_;
};

/// Serves `registry` (plus process uptime) on http://address/metrics.
/// Returns the exposer (owning the HTTP thread) or an error if the address
/// cannot be bound.
absl::StatusOr<std::unique_ptr<prometheus::Exposer>> StartMetricsEndpoint(
    const std::string& address, const std::shared_ptr<prometheus::Registry>& registry);

}  // namespace automoma::server
