#pragma once
// A thread-safe LRU cache of immutable entries, shared by reference count:
// an entry a caller still holds (an in-flight call) is never evicted. Ids
// are content hashes chosen by the caller, so the same content always maps
// to the same entry.
//
// Its bytes count against a CacheBudget (memory_budget.h) that may be shared
// with other caches: the budget bounds the sum over all of them and evicts
// the globally least-recently-used unheld entry, of whatever cache, to make
// room. An entry may name the entries it was built from (sources: their ids
// and the objects), for derived caches (derived_cache.h): it is dropped when
// a source is evicted, and found only while the sources are the same
// objects.
//
// Remembers the ids it evicted, so a later lookup can answer "evicted" rather
// than "unknown".

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "server/memory_budget.h"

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

/// An entry a derived entry was built from: its cache id (empty: none, e.g.
/// no scene) and the object (null when absent).
struct CacheSource {
  std::string id;
  std::shared_ptr<const void> value;
};

template <typename T>
class LruCache final : public CacheBudget::Store {
 public:
  /// `kind` names the cache in messages ("robot", "scene"); `budget` (not
  /// owned, outlives the cache) may be shared with other caches.
  LruCache(std::string kind, CacheBudget* budget) : kind_(std::move(kind)), budget_(budget) {}
  /// A cache with a budget of its own.
  LruCache(std::string kind, uint64_t budget_bytes)
      : kind_(std::move(kind)),
        own_budget_(std::make_unique<CacheBudget>(budget_bytes)),
        budget_(own_budget_.get()) {}
  ~LruCache() {
    // Unlink from a shared budget (its other caches live on).
    CacheBudget::Graveyard graveyard;
    std::lock_guard lock(budget_->mu());
    while (!index_.empty()) budget_->RemoveLocked(index_.begin()->second.handle, &graveyard);
  }

  /// The entry for `id`, marking it most recently used. NOT_FOUND says
  /// whether the id was evicted or never loaded.
  absl::StatusOr<std::shared_ptr<const T>> Get(const std::string& id) {
    std::lock_guard lock(budget_->mu());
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
    return it->second.value;
  }

  /// Looks `id` up without counting a miss; nullptr when absent.
  std::shared_ptr<const T> Find(const std::string& id) {
    std::lock_guard lock(budget_->mu());
    auto it = index_.find(id);
    if (it == index_.end()) return nullptr;
    ++stats_.hits;
    Touch(it->second);
    return it->second.value;
  }

  /// The entry for `id` if it was built from exactly `sources` (the same
  /// objects, in order), else nullptr (a miss).
  std::shared_ptr<const T> FindFrom(const std::string& id,
                                    const std::vector<std::shared_ptr<const void>>& sources) {
    std::lock_guard lock(budget_->mu());
    auto it = index_.find(id);
    if (it == index_.end() || !SameSources(it->second, sources)) {
      ++stats_.misses;
      return nullptr;
    }
    ++stats_.hits;
    Touch(it->second);
    return it->second.value;
  }

  /// Inserts (or returns the existing entry with the same id and sources),
  /// first evicting globally least-recently-used unheld entries until it
  /// fits the budget. RESOURCE_EXHAUSTED for an entry larger than the whole
  /// budget, or when entries held by calls in flight leave no room.
  absl::StatusOr<std::shared_ptr<const T>> Insert(const std::string& id, const std::string& name,
                                                  std::shared_ptr<const T> value, uint64_t bytes,
                                                  std::vector<CacheSource> sources = {}) {
    CacheBudget::Graveyard graveyard;
    std::lock_guard lock(budget_->mu());
    std::vector<std::shared_ptr<const void>> now;
    for (const CacheSource& s : sources) now.push_back(s.value);
    if (auto it = index_.find(id); it != index_.end()) {
      if (SameSources(it->second, now)) {
        Touch(it->second);
        return it->second.value;
      }
      budget_->RemoveLocked(it->second.handle, &graveyard);  // built from older sources
    }
    std::vector<std::string> source_ids;
    std::vector<std::weak_ptr<const void>> refs;
    for (CacheSource& s : sources) {
      if (!s.id.empty()) source_ids.push_back(s.id);
      refs.push_back(s.value);
    }
    auto handle = budget_->AddLocked(this, id, name, bytes, std::move(source_ids), &graveyard);
    if (!handle.ok()) return handle.status();
    Entry& entry = index_[id];
    entry = Entry{name, std::move(value), std::move(refs), bytes, *handle, Now(), 0};
    evicted_.erase(id);
    stats_.bytes += bytes;
    ++stats_.misses;
    return entry.value;
  }

  /// Evicts `id` (and what was built from it) if no caller holds it.
  /// Returns false when held or absent.
  bool Evict(const std::string& id) {
    CacheBudget::Graveyard graveyard;
    std::lock_guard lock(budget_->mu());
    auto it = index_.find(id);
    if (it == index_.end() || HeldLocked(id)) return false;
    budget_->RemoveLocked(it->second.handle, &graveyard);
    return true;
  }

  bool Contains(const std::string& id) {
    std::lock_guard lock(budget_->mu());
    return index_.contains(id);
  }

  std::vector<std::string> Ids() {
    std::lock_guard lock(budget_->mu());
    std::vector<std::string> ids;
    for (const auto& [id, e] : index_) ids.push_back(id);
    return ids;
  }

  std::vector<CacheEntryInfo> Entries() {
    std::lock_guard lock(budget_->mu());
    std::vector<CacheEntryInfo> out;
    const auto now = Now();
    for (const auto& [id, e] : index_) {
      out.push_back({id, e.name, e.bytes, static_cast<uint32_t>(e.value.use_count() - 1),
                     std::chrono::duration<double>(now - e.last_used).count(), e.hits});
    }
    std::sort(out.begin(), out.end(), [](const CacheEntryInfo& a, const CacheEntryInfo& b) {
      return a.last_used_s_ago < b.last_used_s_ago;  // most recently used first
    });
    return out;
  }

  CacheStats Stats() {
    std::lock_guard lock(budget_->mu());
    CacheStats s = stats_;
    s.entries = index_.size();
    return s;
  }

  const std::string& kind() const override { return kind_; }
  CacheBudget& budget() { return *budget_; }

  // CacheBudget::Store, called with the budget's lock held.
  bool HeldLocked(const std::string& key) const override {
    auto it = index_.find(key);
    return it != index_.end() && it->second.value.use_count() > 1;
  }
  void DropLocked(const std::string& key, CacheBudget::Graveyard* graveyard) override {
    auto it = index_.find(key);
    if (it == index_.end()) return;
    stats_.bytes -= it->second.bytes;
    ++stats_.evictions;
    evicted_.insert(key);
    graveyard->Bury(std::move(it->second.value), it->second.bytes);
    index_.erase(it);
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Entry {
    std::string name;
    std::shared_ptr<const T> value;
    std::vector<std::weak_ptr<const void>> sources;
    uint64_t bytes = 0;
    CacheBudget::Handle handle;
    Clock::time_point last_used;
    uint64_t hits = 0;
  };

  static Clock::time_point Now() { return Clock::now(); }

  static bool SameSources(const Entry& e, const std::vector<std::shared_ptr<const void>>& now) {
    if (e.sources.size() != now.size()) return false;
    for (size_t i = 0; i < now.size(); ++i) {
      if (e.sources[i].lock() != now[i]) return false;
    }
    return true;
  }

  void Touch(Entry& e) {
    e.last_used = Now();
    ++e.hits;
    budget_->TouchLocked(e.handle);
  }

  std::string kind_;
  std::unique_ptr<CacheBudget> own_budget_;
  CacheBudget* budget_;
  std::unordered_map<std::string, Entry> index_;  // guarded by budget_->mu()
  std::unordered_set<std::string> evicted_;
  CacheStats stats_;
};

}  // namespace automoma::server
