#include "server/metrics.h"

#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>

#include "absl/strings/str_cat.h"

namespace automoma::server {
namespace {

// Latency buckets from 100 µs to 60 s (IK calls are sub-millisecond, dataset
// jobs minutes).
prometheus::Histogram::BucketBoundaries LatencyBuckets() {
  return {1e-4, 2.5e-4, 5e-4, 1e-3, 2.5e-3, 5e-3, 0.01, 0.025, 0.05, 0.1,
          0.25, 0.5,    1.0,  2.5,  5.0,    10.0, 30.0, 60.0};
}

// automoma_process_uptime_seconds, computed when scraped.
class UptimeCollectable : public prometheus::Collectable {
 public:
  std::vector<prometheus::MetricFamily> Collect() const override {
    prometheus::MetricFamily family;
    family.name = "automoma_process_uptime_seconds";
    family.help = "Seconds since the server started";
    family.type = prometheus::MetricType::Gauge;
    prometheus::ClientMetric metric;
    metric.gauge.value =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    family.metric.push_back(metric);
    return {family};
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

Metrics::Metrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      requests_(prometheus::BuildCounter()
                    .Name("automoma_rpc_requests_total")
                    .Help("Finished RPCs by method and gRPC status code")
                    .Register(*registry_)),
      latency_(prometheus::BuildHistogram()
                   .Name("automoma_rpc_latency_seconds")
                   .Help("RPC latency from first byte to status, by method")
                   .Register(*registry_)),
      start_(std::chrono::steady_clock::now()) {}

void Metrics::RecordRpc(const std::string& method, const std::string& code, double latency_s) {
  requests_.Add({{"method", method}, {"code", code}}).Increment();
  latency_.Add({{"method", method}}, LatencyBuckets()).Observe(latency_s);
}

absl::StatusOr<std::unique_ptr<prometheus::Exposer>> StartMetricsEndpoint(
    const std::string& address, const std::shared_ptr<prometheus::Registry>& registry) {
  static const auto uptime = std::make_shared<UptimeCollectable>();
  try {
    auto exposer = std::make_unique<prometheus::Exposer>(address, /*num_threads=*/1);
    exposer->RegisterCollectable(registry);
    exposer->RegisterCollectable(uptime);
    return exposer;
  } catch (const std::exception& e) {
    return absl::UnavailableError(
        absl::StrCat("cannot serve metrics on '", address, "': ", e.what()));
  }
}

}  // namespace automoma::server
