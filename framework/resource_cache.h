#pragma once

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace haystack {

/// Read-only data shared by the instances of a scene (meshes read from files, rest-state
/// precomputations), keyed by content: the key must change whenever the content would.
/// Thread-safe; values are immutable once made.
class ResourceCache {
 public:
  /// The value stored under `key`, making it with `make` on first use.
  template <class T>
  std::shared_ptr<const T> getOrMake(const std::string& key,
                                     const std::function<std::shared_ptr<const T>()>& make) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = entries_.find(key);
      if (it != entries_.end()) {
        ++hits_;
        return std::any_cast<std::shared_ptr<const T>>(it->second);
      }
    }
    // Made outside the lock so a slow load does not stall other threads' look-ups; two threads
    // may make the same value once each, and the first stored wins.
    auto value = make();
    if (!value) return value;
    std::lock_guard<std::mutex> lock(mutex_);
    auto [it, inserted] = entries_.emplace(key, value);
    if (!inserted) ++hits_;
    return std::any_cast<std::shared_ptr<const T>>(it->second);
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
  }
  std::size_t hits() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return hits_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::any> entries_;
  std::size_t hits_ = 0;
};

}  // namespace haystack
