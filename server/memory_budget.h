#pragma once
// CacheBudget: ONE byte budget over everything the server caches — robots,
// objects, VKCs and scenes (LruCache) and the contexts derived from them (IK
// collision models, validation and planning contexts; DerivedCache) — so the
// sum of their estimated bytes never exceeds ServerConfig::cache_budget_bytes.
// A budget per kind let each kind fill the whole budget (defect 9 of issue
// #14: 38.8 MiB cached under 32 MiB, derived contexts not counted at all).
//
// The budget keeps one least-recently-used order across all the caches
// registered with it (Store) and, to make room, evicts the globally oldest
// entry that no caller holds, whatever its kind. A derived entry names the
// primary entries it was built from (source ids); evicting a source drops
// its derived entries with it, since they point into it and are useless once
// it is reloaded.
//
// Locking: one mutex (mu()) guards the budget and every registered store, so
// eviction may drop entries of any store without lock-ordering trouble. The
// stores lock it for every operation; nothing slow runs under it: values
// evicted under the lock go to a Graveyard that frees them after the lock is
// released (a scene's ESDF can be hundreds of MiB), and then hands freed
// memory back to the OS (malloc_trim), so RSS follows the accounted bytes.

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace automoma::server {

/// Asks malloc to return free memory to the OS (glibc malloc_trim(0): every
/// arena, not only the top of the heap). Without it glibc keeps freed heap
/// pages mapped and RSS stays at its peak after evictions. No-op elsewhere.
void ReturnFreedMemoryToOs();

/// "12.3 MiB", for messages.
std::string MiB(uint64_t bytes);

class CacheBudget {
 public:
  /// Values dropped under the budget's lock, freed when the graveyard goes
  /// (declare it BEFORE the lock_guard, so it is destroyed after the lock is
  /// released). Trims the heap when it freed at least kTrimBytes.
  class Graveyard {
   public:
    static constexpr uint64_t kTrimBytes = 1 << 20;
    Graveyard() = default;
    Graveyard(const Graveyard&) = delete;
    Graveyard& operator=(const Graveyard&) = delete;
    ~Graveyard();
    void Bury(std::shared_ptr<const void> value, uint64_t bytes);

   private:
    std::vector<std::shared_ptr<const void>> values_;
    uint64_t bytes_ = 0;
  };

  /// A cache registered with the budget. The budget calls these with mu()
  /// held; they must not call back into the budget.
  class Store {
   public:
    virtual const std::string& kind() const = 0;
    /// Whether a caller besides the cache holds the entry (never evicted).
    virtual bool HeldLocked(const std::string& key) const = 0;
    /// Forgets the entry (the budget has already unlinked it), burying its value.
    virtual void DropLocked(const std::string& key, Graveyard* graveyard) = 0;

   protected:
    ~Store() = default;
  };

  struct Node {
    Store* store;
    std::string key;
    uint64_t bytes;
    std::vector<std::string> sources;  // keys of the primary entries it was built from
  };
  using Handle = std::list<Node>::iterator;

  explicit CacheBudget(uint64_t budget_bytes) : budget_(budget_bytes) {}
  CacheBudget(const CacheBudget&) = delete;
  CacheBudget& operator=(const CacheBudget&) = delete;

  uint64_t budget_bytes() const { return budget_; }
  uint64_t used_bytes();
  /// Highest used_bytes() ever (it never exceeds the budget; tests check).
  uint64_t peak_bytes();
  /// Bytes of entries a caller holds now (cannot be evicted).
  uint64_t held_bytes();

  /// Evicts least-recently-used unheld entries until `bytes` more fit, for a
  /// build that is about to allocate them (so the process peaks near the
  /// budget, not above it). RESOURCE_EXHAUSTED, evicting nothing, when
  /// `bytes` cannot fit even with every unheld entry gone; `what` names the
  /// entry ("scene 'kitchen' needs ~40.0 MiB (ESDF 250×250×100 at 0.02 m)").
  absl::Status MakeRoom(uint64_t bytes, const std::string& what);

  /// Evicts every unheld entry (and what is freed by that: a VKC's robot).
  /// Returns the evicted entries as (kind, key).
  std::vector<std::pair<std::string, std::string>> EvictAllUnheld();

  // ---- for the stores, with mu() held.
  std::mutex& mu() { return mu_; }
  /// Makes room (as MakeRoom) and links a new most-recently-used node.
  /// `store`.kind() and `name` are for the error message.
  absl::StatusOr<Handle> AddLocked(Store* store, std::string key, const std::string& name,
                                   uint64_t bytes, std::vector<std::string> sources,
                                   Graveyard* graveyard);
  void TouchLocked(Handle handle);
  /// Unlinks the node, drops it from its store, and drops (recursively)
  /// every node built from it.
  void RemoveLocked(Handle handle, Graveyard* graveyard);

 private:
  absl::Status MakeRoomLocked(uint64_t bytes, const std::string& what, Graveyard* graveyard);
  bool FitsAfterEvictionLocked(uint64_t bytes) const;

  const uint64_t budget_;
  std::mutex mu_;
  std::list<Node> lru_;  // most recent first
  uint64_t used_ = 0;
  uint64_t peak_ = 0;
  // Source key → the nodes built from it.
  std::unordered_multimap<std::string, Handle> dependents_;
};

}  // namespace automoma::server
