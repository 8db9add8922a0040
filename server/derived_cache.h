#pragma once
// DerivedCache: values derived from cache entries — a validation or planning
// context from a VKC and a scene, a collision model from a model and a scene
// — keyed by a string and valid only while the entries they were built from
// are the ones the caller holds now. Their bytes count against the same
// CacheBudget as the entries (memory_budget.h): a derived context is often
// larger than its sources (its own ESDF), so leaving it out let the process
// grow far past the budget. It keeps weak references to its sources, so the
// sources stay evictable; evicting a source drops the entries built from it
// (the budget tracks the source ids), and a source reloaded under the same id
// (a new object) misses. Thread-safe.

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/lru_cache.h"
#include "server/memory_budget.h"

namespace automoma::server {

template <typename Value, typename... Sources>
class DerivedCache {
 public:
  /// `kind` names the cache in ListCache and messages ("planning_context").
  DerivedCache(std::string kind, CacheBudget* budget) : cache_(std::move(kind), budget) {}

  /// The value built from exactly these sources (null sources allowed: a
  /// missing scene), or null.
  std::shared_ptr<const Value> Find(const std::string& key,
                                    const std::shared_ptr<const Sources>&... sources) {
    return cache_.FindFrom(key, {std::shared_ptr<const void>(sources)...});
  }

  /// Stores `value` for `key`, built from `sources` whose cache ids are
  /// `source_ids` (same order; "" for a null source), evicting LRU entries
  /// to make room. Returns the cached value (another caller's, if it stored
  /// one first). RESOURCE_EXHAUSTED as LruCache::Insert.
  absl::StatusOr<std::shared_ptr<const Value>> Insert(
      const std::string& key, const std::string& name, std::shared_ptr<const Value> value,
      uint64_t bytes, const std::vector<std::string>& source_ids,
      const std::shared_ptr<const Sources>&... sources) {
    std::vector<std::shared_ptr<const void>> refs = {std::shared_ptr<const void>(sources)...};
    std::vector<CacheSource> named;
    for (size_t i = 0; i < refs.size(); ++i)
      named.push_back({i < source_ids.size() && refs[i] ? source_ids[i] : "", refs[i]});
    return cache_.Insert(key, name, std::move(value), bytes, std::move(named));
  }

  LruCache<Value>& cache() { return cache_; }

 private:
  LruCache<Value> cache_;
};

}  // namespace automoma::server
