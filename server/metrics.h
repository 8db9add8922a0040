#pragma once
// Prometheus metrics of the service (text format on /metrics via prometheus-cpp).
// One place records every RPC: the interceptor in metrics_interceptor.h.

#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "server/dynamic_batcher.h"
#include "server/lru_cache.h"

#include "absl/status/statusor.h"

namespace automoma::server {

class Metrics {
 public:
  Metrics();

  /// Counts one finished RPC: automoma_rpc_requests_total{method,code} and
  /// automoma_rpc_latency_seconds{method}. `method` is the short name ("Plan").
  void RecordRpc(const std::string& method, const std::string& code, double latency_s);

  /// A call refused by bearer-token auth before any handler (so the RPC
  /// counters never see it): automoma_auth_rejections_total{code}, code
  /// UNAUTHENTICATED or PERMISSION_DENIED.
  void RecordAuthRejection(const std::string& code);

  /// Per-item outcome of a batch RPC: automoma_item_outcomes_total{rpc,status}
  /// (status = ItemStatus name, e.g. "SUCCESS", "IK_FAIL").
  void RecordOutcome(const std::string& rpc, const std::string& status);
  /// automoma_valid_trajectories_total (its rate is the throughput).
  void AddValidTrajectories(double n);

  /// Batch-size and queue-wait histograms, queue-depth and busy-worker gauges
  /// of one batcher, labelled rpc=<rpc>.
  BatcherObserver MakeBatcherObserver(const std::string& rpc);

  /// Cache gauges/counters by kind (entries, bytes, hits, misses,
  /// evictions), read from `provider` at scrape time.
  struct CacheReading {
    std::string kind;
    CacheStats stats;
  };
  void SetCacheProvider(std::function<std::vector<CacheReading>()> provider);

  const std::shared_ptr<prometheus::Registry>& registry() const { return registry_; }
  /// Collectables computed at scrape time (uptime, caches).
  const std::shared_ptr<prometheus::Collectable>& computed() const { return computed_; }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<prometheus::Collectable> computed_;
  prometheus::Family<prometheus::Counter>& requests_;
  prometheus::Family<prometheus::Histogram>& latency_;
  prometheus::Family<prometheus::Counter>& outcomes_;
  prometheus::Family<prometheus::Counter>& auth_rejections_;
  prometheus::Counter& valid_trajectories_;
  prometheus::Family<prometheus::Histogram>& batch_size_;
  prometheus::Family<prometheus::Histogram>& queue_wait_;
  prometheus::Family<prometheus::Gauge>& queue_depth_;
  prometheus::Family<prometheus::Gauge>& busy_workers_;
};

/// Serves the metrics on http://address/metrics. Returns the exposer (owning
/// the HTTP thread) or an error if the address cannot be bound.
absl::StatusOr<std::unique_ptr<prometheus::Exposer>> StartMetricsEndpoint(
    const std::string& address, const Metrics& metrics);

}  // namespace automoma::server
