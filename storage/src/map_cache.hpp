#pragma once
// What GetMap and ListMaps return, kept between calls: maps change seldom and are read often.
// Each entry carries the database's maps version it was read at (Database::MapsVersion, taken
// before its read began); a lookup at any other version misses, and the first entry stored at a
// newer version drops all older ones.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "seekd/storage/records.hpp"

namespace seekd::storage::internal {

template <typename Key, typename Value>
class VersionedCache {
 public:
  template <typename K>
  std::optional<Value> Get(std::uint64_t version, const K& key) {
    std::lock_guard lock(mutex_);
    if (version != version_) return std::nullopt;
    auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }

  void Put(std::uint64_t version, Key key, const Value& value) {
    std::lock_guard lock(mutex_);
    if (version < version_) return;  // read before a change the cache has seen
    if (version > version_ || entries_.size() >= kMaxEntries) {
      entries_.clear();
      version_ = version;
    }
    entries_.insert_or_assign(std::move(key), value);
  }

 private:
  static constexpr std::size_t kMaxEntries = 256;  // a home has a few maps; callers may vary
  std::mutex mutex_;
  std::uint64_t version_ = 0;
  std::map<Key, Value, std::less<>> entries_;
};

struct MapCache {
  VersionedCache<std::string, MapRecord> by_reference;                  // GetMap
  VersionedCache<std::pair<std::int64_t, int>, Page<MapRecord>> pages;  // ListMaps
};

}  // namespace seekd::storage::internal
