#pragma once
// Objects' reference images and detections' photos. The caller validates image content; this
// stores bytes.

#include <string>
#include <string_view>
#include <vector>

#include "seekd/storage/database.hpp"

namespace seekd::storage {

struct ObjectImageRecord {
  std::string id;  // "img-3"
  std::string object;
  std::string media_type;
  int width = 0, height = 0;
  std::int64_t bytes = 0;
  std::string created_at;
};

struct ObjectImage {
  ObjectImageRecord record;
  std::string data;
};

struct PhotoRecord {
  std::string id;  // "photo-7"
  std::string search_id;
  std::string object;
  std::string jpeg;
};

class ImageRepository {
 public:
  explicit ImageRepository(Database& db) : db_(db) {}
  // NOT_FOUND for an unknown object; RESOURCE_EXHAUSTED when it has max_per_object already.
  [[nodiscard]] Result<ObjectImageRecord> AddObjectImage(std::string_view object,
                                                         std::string_view media_type, int width,
                                                         int height, std::string_view data,
                                                         int max_per_object);
  // NOT_FOUND for an unknown object.
  [[nodiscard]] Result<std::vector<ObjectImageRecord>> ListObjectImages(std::string_view object);
  // NOT_FOUND for an unknown image.
  [[nodiscard]] Status DeleteObjectImage(std::string_view image_id);
  // One image with its data. NOT_FOUND for an unknown image.
  [[nodiscard]] Result<ObjectImage> GetObjectImage(std::string_view image_id);

  // Taken at `taken_at_s` (Unix seconds). NOT_FOUND for an unknown search.
  [[nodiscard]] Result<std::string> AddPhoto(std::string_view search_id, std::string_view object,
                                             std::string_view jpeg, double taken_at_s);
  // Deletes the photos taken before `cutoff_s` (Unix seconds); returns how many.
  [[nodiscard]] Result<int> DeletePhotosBefore(double cutoff_s);
  // NOT_FOUND for an unknown photo.
  [[nodiscard]] Result<PhotoRecord> GetPhoto(std::string_view photo_id);

 private:
  Database& db_;
};

}  // namespace seekd::storage
