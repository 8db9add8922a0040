#include "server/metrics.h"

#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>

#include <mutex>

#include "absl/strings/str_cat.h"

namespace automoma::server {
namespace {

// Latency buckets from 100 µs to 60 s (IK calls are sub-millisecond, dataset
// jobs minutes).
prometheus::Histogram::BucketBoundaries LatencyBuckets() {
  return {1e-4, 2.5e-4, 5e-4, 1e-3, 2.5e-3, 5e-3, 0.01, 0.025, 0.05,
          0.1,  0.25,   0.5,  1.0,  2.5,    5.0,  10.0, 30.0,  60.0};
}

prometheus::MetricFamily Family(const char* name, const char* help, prometheus::MetricType type) {
  prometheus::MetricFamily family;
  family.name = name;
  family.help = help;
  family.type = type;
  return family;
}

// Metrics computed when scraped: process uptime and the caches' state.
class ComputedCollectable : public prometheus::Collectable {
 public:
  std::vector<prometheus::MetricFamily> Collect() const override {
    auto uptime = Family("automoma_process_uptime_seconds", "Seconds since the server started",
                         prometheus::MetricType::Gauge);
    prometheus::ClientMetric metric;
    metric.gauge.value =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    uptime.metric.push_back(metric);
    std::vector<prometheus::MetricFamily> families = {uptime};

    std::function<std::vector<Metrics::CacheReading>()> provider;
    {
      std::lock_guard lock(mu_);
      provider = provider_;
    }
    if (!provider) return families;
    using prometheus::MetricType;
    auto entries = Family("automoma_cache_entries", "Entries in the cache", MetricType::Gauge);
    auto bytes =
        Family("automoma_cache_bytes", "Estimated bytes held by the cache", MetricType::Gauge);
    auto hits = Family("automoma_cache_hits_total", "Cache lookups that found the entry",
                       MetricType::Counter);
    auto misses =
        Family("automoma_cache_misses_total", "Cache lookups that did not", MetricType::Counter);
    auto evictions = Family("automoma_cache_evictions_total", "Entries evicted (budget or Evict)",
                            MetricType::Counter);
    for (const auto& reading : provider()) {
      auto add = [&](prometheus::MetricFamily& f, double value, bool counter) {
        prometheus::ClientMetric m;
        m.label.push_back({"kind", reading.kind});
        (counter ? m.counter.value : m.gauge.value) = value;
        f.metric.push_back(m);
      };
      add(entries, reading.stats.entries, false);
      add(bytes, reading.stats.bytes, false);
      add(hits, reading.stats.hits, true);
      add(misses, reading.stats.misses, true);
      add(evictions, reading.stats.evictions, true);
    }
    families.insert(families.end(), {entries, bytes, hits, misses, evictions});
    return families;
  }

  void SetProvider(std::function<std::vector<Metrics::CacheReading>()> provider) {
    std::lock_guard lock(mu_);
    provider_ = std::move(provider);
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  mutable std::mutex mu_;
  std::function<std::vector<Metrics::CacheReading>()> provider_;
};

prometheus::Histogram::BucketBoundaries BatchSizeBuckets() {
  return {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 4096};
}

}  // namespace

Metrics::Metrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      computed_(std::make_shared<ComputedCollectable>()),
      requests_(prometheus::BuildCounter()
                    .Name("automoma_rpc_requests_total")
                    .Help("Finished RPCs by method and gRPC status code")
                    .Register(*registry_)),
      latency_(prometheus::BuildHistogram()
                   .Name("automoma_rpc_latency_seconds")
                   .Help("RPC latency from first byte to status, by method")
                   .Register(*registry_)),
      outcomes_(prometheus::BuildCounter()
                    .Name("automoma_item_outcomes_total")
                    .Help("Per-item outcomes of batch RPCs (IK, plan, validate) by ItemStatus")
                    .Register(*registry_)),
      auth_rejections_(prometheus::BuildCounter()
                           .Name("automoma_auth_rejections_total")
                           .Help("Calls refused by bearer-token auth, by gRPC status code")
                           .Register(*registry_)),
      valid_trajectories_(prometheus::BuildCounter()
                              .Name("automoma_valid_trajectories_total")
                              .Help("Trajectories that passed validation (rate = throughput)")
                              .Register(*registry_)
                              .Add({})),
      batch_size_(prometheus::BuildHistogram()
                      .Name("automoma_batch_size")
                      .Help("Items per solver batch, by RPC")
                      .Register(*registry_)),
      queue_wait_(prometheus::BuildHistogram()
                      .Name("automoma_queue_wait_seconds")
                      .Help("Time items waited in the batching queue, by RPC")
                      .Register(*registry_)),
      queue_depth_(prometheus::BuildGauge()
                       .Name("automoma_queue_depth")
                       .Help("Items waiting in the batching queue, by RPC")
                       .Register(*registry_)),
      busy_workers_(prometheus::BuildGauge()
                        .Name("automoma_busy_workers")
                        .Help("Worker threads solving a batch, by RPC")
                        .Register(*registry_)) {}

void Metrics::RecordOutcome(const std::string& rpc, const std::string& status) {
  outcomes_.Add({{"rpc", rpc}, {"status", status}}).Increment();
}

void Metrics::RecordAuthRejection(const std::string& code) {
  auth_rejections_.Add({{"code", code}}).Increment();
}

void Metrics::AddValidTrajectories(double n) { valid_trajectories_.Increment(n); }

BatcherObserver Metrics::MakeBatcherObserver(const std::string& rpc) {
  auto* size = &batch_size_.Add({{"rpc", rpc}}, BatchSizeBuckets());
  auto* wait = &queue_wait_.Add({{"rpc", rpc}}, LatencyBuckets());
  auto* depth = &queue_depth_.Add({{"rpc", rpc}});
  auto* busy = &busy_workers_.Add({{"rpc", rpc}});
  return BatcherObserver{
      .on_batch = [size](int n) { size->Observe(n); },
      .on_queue_wait = [wait](double s) { wait->Observe(s); },
      .on_queue_depth = [depth](int n) { depth->Set(n); },
      .on_busy_workers = [busy](int n) { busy->Set(n); },
  };
}

void Metrics::SetCacheProvider(std::function<std::vector<CacheReading>()> provider) {
  static_cast<ComputedCollectable*>(computed_.get())->SetProvider(std::move(provider));
}

void Metrics::RecordRpc(const std::string& method, const std::string& code, double latency_s) {
  requests_.Add({{"method", method}, {"code", code}}).Increment();
  latency_.Add({{"method", method}}, LatencyBuckets()).Observe(latency_s);
}

absl::StatusOr<std::unique_ptr<prometheus::Exposer>> StartMetricsEndpoint(
    const std::string& address, const Metrics& metrics) {
  try {
    auto exposer = std::make_unique<prometheus::Exposer>(address, /*num_threads=*/1);
    exposer->RegisterCollectable(metrics.registry());
    exposer->RegisterCollectable(metrics.computed());
    return exposer;
  } catch (const std::exception& e) {
    return absl::UnavailableError(
        absl::StrCat("cannot serve metrics on '", address, "': ", e.what()));
  }
}

}  // namespace automoma::server
