#include "map_cache.hpp"

namespace seekd::storage::internal {

std::optional<MapRecord> MapCache::Get(std::uint64_t version, std::string_view reference) {
  std::lock_guard lock(mutex_);
  if (version != version_) return std::nullopt;
  auto it = by_reference_.find(reference);
  if (it == by_reference_.end()) return std::nullopt;
  return it->second;
}

void MapCache::Put(std::uint64_t version, std::string_view reference, const MapRecord& record) {
  std::lock_guard lock(mutex_);
  if (!Current(version)) return;
  by_reference_.insert_or_assign(std::string(reference), record);
}

std::optional<Page<MapRecord>> MapCache::List(std::uint64_t version, const PageRequest& page) {
  std::lock_guard lock(mutex_);
  if (version != version_) return std::nullopt;
  auto it = pages_.find({page.after_row, page.limit});
  if (it == pages_.end()) return std::nullopt;
  return it->second;
}

void MapCache::PutList(std::uint64_t version, const PageRequest& page,
                       const Page<MapRecord>& maps) {
  std::lock_guard lock(mutex_);
  if (!Current(version)) return;
  pages_.insert_or_assign({page.after_row, page.limit}, maps);
}

bool MapCache::Current(std::uint64_t version) {
  if (version < version_) return false;  // read before a change the cache has seen
  if (version > version_ || by_reference_.size() + pages_.size() >= kMaxEntries) {
    by_reference_.clear();
    pages_.clear();
    version_ = version;
  }
  return true;
}

}  // namespace seekd::storage::internal
