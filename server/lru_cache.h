#pragma once
// A thread-safe, memory-bounded LRU cache of immutable entries, shared by
// reference count: an entry a caller still holds (an in-flight call) is never
// evicted. Ids are content hashes chosen by the caller, so the same content
// always maps to the same entry.
//
// Remembers the ids it evicted, so a later lookup can answer "evicted" rather
// than "unknown".

#include <chrono>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"

namespace automoma::server {

struct CacheStats {
  uint64_t entries = 0;
  uint64_t bytes = 0;
  uint64_t hits = 0;
  uint64_t misses = 0;
  uint64_t evictions = 0;
};

struct CacheEntryInfo {
  std::string id;
  std::string name;
  uint64_t bytes = 0;
  uint32_t in_use = 0;  // holders besides the cache
  double last_used_s_ago = 0;
  uint64_t hits = 0;
};

template <typename T>
class LruCache {
 public:
  /// `kind` names the cache in messages ("robot", "scene").
  LruCache(std::string kind, uint64_t budget_bytes)
      : kind_(std::move(kind)), budget_(budget_bytes) {}

  /// The entry for `id`, marking it most recently used. NOT_FOUND says
  /// whether the id was evicted or never loaded.
  absl::StatusOr<std::shared_ptr<const T>> Get(const std::string& id) {
    std::lock_guard lock(mu_);
    auto it = index_.find(id);
    if (it == index_.end()) {
      ++stats_.misses;
      if (evicted_.contains(id)) {
        return absl::NotFoundError(
            absl::StrCat(kind_, " '", id, "' was evicted from the cache; load it again"));
      }
      return absl::NotFoundError(absl::StrCat("unknown ", kind_, " id '", id, "'"));
    }
    ++stats_.hits;
    Touch(it->second);
    return it->second->value;
  }

  /// Looks `id` up without counting a miss; nullptr when absent.
  std::shared_ptr<const T> Find(const std::string& id) {
    std::lock_guard lock(mu_);
    auto it = index_.find(id);
    if (it == index_.end()) return nullptr;
    ++stats_.hits;
    Touch(it->second);
    return it->second->value;
  }

  /// Inserts (or returns the existing entry with the same id), then evicts
  /// least-recently-used unheld entries until within budget. An entry larger
  /// than the whole budget is RESOURCE_EXHAUSTED.
  absl::StatusOr<std::shared_ptr<const T>> Insert(const std::string& id, const std::string& name,
                                                  std::shared_ptr<const T> value, uint64_t bytes) {
    std::lock_guard lock(mu_);
    if (auto it = index_.find(id); it != index_.end()) {
      Touch(it->second);
      return it->second->value;
    }
    if (bytes > budget_) {
      return absl::ResourceExhaustedError(absl::StrCat(
          kind_, " '", name, "' needs ", bytes, " bytes, more than the cache budget of ", budget_));
    }
    lru_.push_front(Node{id, name, std::move(value), bytes, Now(), 0});
    index_[id] = lru_.begin();
    evicted_.erase(id);
    stats_.bytes += bytes;
    ++stats_.misses;
    EvictToBudget();
    return lru_.front().value;
  }

  /// Evicts `id` if no caller holds it. Returns false when held or absent.
  bool Evict(const std::string& id) {
    std::lock_guard lock(mu_);
    auto it = index_.find(id);
    if (it == index_.end() || it->second->value.use_count() > 1) return false;
    Remove(it->second);
    return true;
  }

  bool Contains(const std::string& id) {
    std::lock_guard lock(mu_);
    return index_.contains(id);
  }

  std::vector<std::string> Ids() {
    std::lock_guard lock(mu_);
    std::vector<std::string> ids;
    for (const auto& n : lru_) ids.push_back(n.id);
    return ids;
  }

  std::vector<CacheEntryInfo> Entries() {
    std::lock_guard lock(mu_);
    std::vector<CacheEntryInfo> out;
    const auto now = Now();
    for (const auto& n : lru_) {
      out.push_back({n.id, n.name, n.bytes, static_cast<uint32_t>(n.value.use_count() - 1),
                     std::chrono::duration<double>(now - n.last_used).count(), n.hits});
    }
    return out;
  }

  CacheStats Stats() {
    std::lock_guard lock(mu_);
    CacheStats s = stats_;
    s.entries = lru_.size();
    return s;
  }

  const std::string& kind() const { return kind_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Node {
    std::string id;
    std::string name;
    std::shared_ptr<const T> value;
    uint64_t bytes;
    Clock::time_point last_used;
    uint64_t hits;
  };
  using Iterator = typename std::list<Node>::iterator;

  static Clock::time_point Now() { return Clock::now(); }

  void Touch(Iterator it) {
    it->last_used = Now();
    ++it->hits;
    lru_.splice(lru_.begin(), lru_, it);
  }

  void Remove(Iterator it) {
    stats_.bytes -= it->bytes;
    ++stats_.evictions;
    evicted_.insert(it->id);
    index_.erase(it->id);
    lru_.erase(it);
  }

  // Oldest first; skips entries held elsewhere (use_count > 1), and never
  // the newest entry, which the caller is about to receive.
  void EvictToBudget() {
    for (auto it = std::prev(lru_.end()); stats_.bytes > budget_ && it != lru_.begin();) {
      auto victim = it--;
      if (victim->value.use_count() == 1) Remove(victim);
    }
  }

  std::string kind_;
  uint64_t budget_;
  std::mutex mu_;
  std::list<Node> lru_;
  std::unordered_map<std::string, Iterator> index_;
  std::unordered_set<std::string> evicted_;
  CacheStats stats_;
};

}  // namespace automoma::server
