#pragma once
// DerivedCache: values derived from cache entries — a validation or planning
// context from a VKC and a scene, a collision model from a model and a scene
// — keyed by a string and valid only while the entries they were built from
// are the ones the caller holds now. It keeps weak references to those
// sources, so the LRU caches can still evict them; an entry whose source has
// gone is dropped at the next insert, and a source that was reloaded under
// the same id (a new object) misses. Thread-safe.

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>

namespace automoma::server {

template <typename Value, typename... Sources>
class DerivedCache {
 public:
  /// The value built from exactly these sources (null sources allowed: a
  /// missing scene), or null.
  std::shared_ptr<const Value> Find(const std::string& key,
                                    const std::shared_ptr<const Sources>&... sources) {
    std::lock_guard lock(mu_);
    auto it = entries_.find(key);
    if (it == entries_.end() || !it->second.SameSources(sources...)) return nullptr;
    return it->second.value;
  }

  /// Stores `value` for `key` and drops the entries whose sources expired.
  void Insert(const std::string& key, std::shared_ptr<const Value> value,
              const std::shared_ptr<const Sources>&... sources) {
    std::lock_guard lock(mu_);
    for (auto it = entries_.begin(); it != entries_.end();) {
      it = it->second.Expired() ? entries_.erase(it) : std::next(it);
    }
    entries_[key] = Entry{{Source<Sources>{sources, sources != nullptr}...}, std::move(value)};
  }

 private:
  template <typename S>
  struct Source {
    std::weak_ptr<const S> ref;
    bool present = false;  // a null source (no scene) never expires
  };
  struct Entry {
    std::tuple<Source<Sources>...> sources;
    std::shared_ptr<const Value> value;

    bool SameSources(const std::shared_ptr<const Sources>&... now) const {
      return std::apply([&](const auto&... s) { return ((s.ref.lock() == now) && ...); }, sources);
    }
    bool Expired() const {
      return std::apply([](const auto&... s) { return ((s.present && s.ref.expired()) || ...); },
                        sources);
    }
  };

  std::mutex mu_;
  std::map<std::string, Entry> entries_;
};

}  // namespace automoma::server
