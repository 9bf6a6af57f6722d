#pragma once
// Repositories over one Database. Every write runs in a transaction; bad input is rejected before
// anything is written. A "reference" is an id or a unique name.

#include <optional>
#include <string_view>

#include "seekd/maps/geojson.hpp"
#include "seekd/storage/database.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::storage {

// The migrations compiled into seekd (storage/migrations/*.sql), in order.
const std::vector<Migration>& SeekdMigrations();

class MapRepository {
 public:
  explicit MapRepository(Database& db) : db_(db) {}
  // ALREADY_EXISTS when the name is taken.
  [[nodiscard]] Result<MapRecord> Create(const NewMap& map);
  // NOT_FOUND when no map has that id or name. Get and List answer from the database's map
  // cache while no transaction has changed a map or location since (outside a transaction).
  [[nodiscard]] Result<MapRecord> Get(std::string_view reference);
  [[nodiscard]] Result<Page<MapRecord>> List(const PageRequest& page);
  [[nodiscard]] Result<maps::OccupancyGrid> LoadGrid(std::string_view map_id);
  [[nodiscard]] Result<MapSource> LoadSource(std::string_view map_id);
  // FAILED_PRECONDITION while locations or searches refer to the map, unless force (then they
  // go too, searches with their events).
  // Returns the number of locations deleted.
  [[nodiscard]] Result<int> Delete(std::string_view reference, bool force);

 private:
  Result<MapRecord> Read(std::string_view reference);  // from SQLite
  Result<Page<MapRecord>> ReadPage(const PageRequest& page);
  Database& db_;
};

class LocationRepository {
 public:
  explicit LocationRepository(Database& db) : db_(db) {}
  // Creates objects named by the priors that do not exist yet. ALREADY_EXISTS for a taken name
  // on the map; NOT_FOUND for an unknown map. The spec must already be valid.
  [[nodiscard]] Result<LocationRecord> Create(std::string_view map_id,
                                              const maps::LocationSpec& spec);
  [[nodiscard]] Result<LocationRecord> Get(std::string_view id);
  [[nodiscard]] Result<Page<LocationRecord>> List(std::string_view map_id, const PageRequest& page);
  [[nodiscard]] Result<std::vector<LocationRecord>> ListAll(std::string_view map_id);
  // Replaces the location's name, polygon, height and priors.
  [[nodiscard]] Result<LocationRecord> Update(std::string_view id, const maps::LocationSpec& spec);
  [[nodiscard]] Status Delete(std::string_view id);
  // All or nothing. ALREADY_EXISTS naming the feature whose name the map already has (unless
  // replace_existing, which first deletes the map's locations). `categories` replace the named
  // objects' categories (creating objects not there yet); the caller validates the words.
  [[nodiscard]] Result<ImportResult> Import(std::string_view map_id,
                                            const std::vector<maps::LocationSpec>& specs,
                                            bool replace_existing,
                                            const maps::ObjectCategories& categories = {});

 private:
  Database& db_;
};

class ObjectRepository {
 public:
  explicit ObjectRepository(Database& db) : db_(db) {}
  // `categories` are stored as given (the caller validates them).
  [[nodiscard]] Result<ObjectRecord> Create(std::string_view name,
                                            const std::vector<std::string>& categories = {});
  [[nodiscard]] Result<ObjectRecord> Get(std::string_view reference);
  // Replaces the object's categories. NOT_FOUND for an unknown object.
  [[nodiscard]] Result<ObjectRecord> SetCategories(std::string_view reference,
                                                   const std::vector<std::string>& categories);
  [[nodiscard]] Result<Page<ObjectRecord>> List(const PageRequest& page);
  // FAILED_PRECONDITION while priors name the object, unless force. Returns priors deleted.
  [[nodiscard]] Result<int> Delete(std::string_view reference, bool force);
  // Sets the prior, or clears it when category is nullopt. NOT_FOUND for an unknown location or
  // object.
  [[nodiscard]] Result<PriorRecord> SetPrior(std::string_view location_id, std::string_view object,
                                             std::optional<PriorCategory> category);
  // Either filter may be empty. NOT_FOUND for an unknown filter value.
  [[nodiscard]] Result<std::vector<PriorRecord>> GetPriors(std::string_view location_id,
                                                           std::string_view object);

 private:
  Database& db_;
};

}  // namespace seekd::storage
