#include "server/memory_budget.h"

#include <algorithm>
#include <cstdio>

#include "absl/strings/str_cat.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace automoma::server {

void ReturnFreedMemoryToOs() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

std::string MiB(uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f MiB", static_cast<double>(bytes) / (1 << 20));
  return text;
}

CacheBudget::Graveyard::~Graveyard() {
  values_.clear();
  if (bytes_ >= kTrimBytes) ReturnFreedMemoryToOs();
}

void CacheBudget::Graveyard::Bury(std::shared_ptr<const void> value, uint64_t bytes) {
  values_.push_back(std::move(value));
  bytes_ += bytes;
}

uint64_t CacheBudget::used_bytes() {
  std::lock_guard lock(mu_);
  return used_;
}

uint64_t CacheBudget::peak_bytes() {
  std::lock_guard lock(mu_);
  return peak_;
}

uint64_t CacheBudget::held_bytes() {
  std::lock_guard lock(mu_);
  uint64_t held = 0;
  for (const Node& n : lru_) {
    if (n.store->HeldLocked(n.key)) held += n.bytes;
  }
  return held;
}

bool CacheBudget::FitsAfterEvictionLocked(uint64_t bytes) const {
  uint64_t held = 0;
  for (const Node& n : lru_) {
    if (n.store->HeldLocked(n.key)) held += n.bytes;
  }
  return bytes <= budget_ && held <= budget_ - bytes;
}

absl::Status CacheBudget::MakeRoomLocked(uint64_t bytes, const std::string& what,
                                         Graveyard* graveyard) {
  if (bytes > budget_) {
    return absl::ResourceExhaustedError(
        absl::StrCat(what, ", more than the cache budget of ", MiB(budget_), " (", budget_,
                     " bytes; cache_budget_bytes / --cache-budget-mb)"));
  }
  if (used_ <= budget_ - bytes) return absl::OkStatus();
  if (!FitsAfterEvictionLocked(bytes)) {
    uint64_t held = 0;
    for (const Node& n : lru_) {
      if (n.store->HeldLocked(n.key)) held += n.bytes;
    }
    return absl::ResourceExhaustedError(
        absl::StrCat(what, ", but ", MiB(held), " of the cache budget of ", MiB(budget_),
                     " is held by calls in flight; retry when they finish"));
  }
  // Oldest first, skipping held entries. Removing a node may remove its
  // dependents (anywhere in the list), so restart from the back each time.
  while (used_ > budget_ - bytes) {
    auto victim = lru_.end();
    for (auto it = lru_.end(); it != lru_.begin();) {
      --it;
      if (!it->store->HeldLocked(it->key)) {
        victim = it;
        break;
      }
    }
    if (victim == lru_.end()) break;  // cannot happen after FitsAfterEvictionLocked
    RemoveLocked(victim, graveyard);
  }
  return absl::OkStatus();
}

absl::Status CacheBudget::MakeRoom(uint64_t bytes, const std::string& what) {
  Graveyard graveyard;
  std::lock_guard lock(mu_);
  return MakeRoomLocked(bytes, what, &graveyard);
}

absl::StatusOr<CacheBudget::Handle> CacheBudget::AddLocked(Store* store, std::string key,
                                                           const std::string& name, uint64_t bytes,
                                                           std::vector<std::string> sources,
                                                           Graveyard* graveyard) {
  const absl::Status room = MakeRoomLocked(
      bytes, absl::StrCat(store->kind(), " '", name, "' needs ", bytes, " bytes"), graveyard);
  if (!room.ok()) return room;
  lru_.push_front(Node{store, std::move(key), bytes, std::move(sources)});
  const Handle handle = lru_.begin();
  for (const std::string& source : handle->sources) dependents_.emplace(source, handle);
  used_ += bytes;
  peak_ = std::max(peak_, used_);
  return handle;
}

void CacheBudget::TouchLocked(Handle handle) { lru_.splice(lru_.begin(), lru_, handle); }

void CacheBudget::RemoveLocked(Handle handle, Graveyard* graveyard) {
  // Unlink from the sources' dependent lists.
  for (const std::string& source : handle->sources) {
    auto [begin, end] = dependents_.equal_range(source);
    for (auto it = begin; it != end; ++it) {
      if (it->second == handle) {
        dependents_.erase(it);
        break;
      }
    }
  }
  // The nodes built from this one go with it (their sources are gone).
  std::vector<Handle> dependents;
  auto [begin, end] = dependents_.equal_range(handle->key);
  for (auto it = begin; it != end; ++it) dependents.push_back(it->second);
  for (const Handle d : dependents) RemoveLocked(d, graveyard);
  used_ -= handle->bytes;
  handle->store->DropLocked(handle->key, graveyard);
  lru_.erase(handle);
}

std::vector<std::pair<std::string, std::string>> CacheBudget::EvictAllUnheld() {
  std::vector<std::pair<std::string, std::string>> evicted;
  // Rounds: a value freed in one round (a VKC) can release another (its
  // robot), which the next round then evicts.
  for (bool progress = true; progress;) {
    progress = false;
    Graveyard graveyard;
    std::lock_guard lock(mu_);
    for (auto it = lru_.begin(); it != lru_.end();) {
      if (it->store->HeldLocked(it->key)) {
        ++it;
        continue;
      }
      // Removing drops dependents too, which may be the next node: restart.
      evicted.emplace_back(it->store->kind(), it->key);
      RemoveLocked(it, &graveyard);
      progress = true;
      it = lru_.begin();
    }
  }
  return evicted;
}

}  // namespace automoma::server
