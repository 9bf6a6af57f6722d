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
#include <string_view>
#include <utility>

#include "seekd/storage/records.hpp"

namespace seekd::storage::internal {

class MapCache {
 public:
  std::optional<MapRecord> Get(std::uint64_t version, std::string_view reference);
  void Put(std::uint64_t version, std::string_view reference, const MapRecord& record);
  std::optional<Page<MapRecord>> List(std::uint64_t version, const PageRequest& page);
  void PutList(std::uint64_t version, const PageRequest& page, const Page<MapRecord>& maps);

 private:
  using PageKey = std::pair<std::int64_t, int>;
  static constexpr std::size_t kMaxEntries = 256;  // a home has a few maps; callers may vary
  bool Current(std::uint64_t version);             // under mutex_: may an entry at it be stored?

  std::mutex mutex_;
  std::uint64_t version_ = 0;
  std::map<std::string, MapRecord, std::less<>> by_reference_;
  std::map<PageKey, Page<MapRecord>> pages_;
};

}  // namespace seekd::storage::internal
