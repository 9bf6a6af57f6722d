#pragma once
// The image-based detector's knowledge of the objects: each stored reference image's features,
// computed once (at upload, or at first use after a restart) and kept by image id; and each
// object's first picture, for the simulator's camera.

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "seekd/storage/database.hpp"
#include "seekd/storage/image_repository.hpp"
#include "seekd/vision/recogniser.hpp"

namespace seekd::server {

struct CheckedImage {
  std::string media_type;
  cv::Mat grey;
  vision::ObjectModel model;
};

class ObjectModels {
 public:
  static constexpr std::size_t kMaxImageBytes = 8u << 20;
  static constexpr long kMaxImagePixels = 16'000'000;
  static constexpr int kMaxImagesPerObject = 8;

  ObjectModels(storage::Database& db, vision::RecogniserOptions options = {})
      : db_(db), recogniser_(options) {}

  // An upload, decoded and modelled. INVALID_ARGUMENT for what is not a PNG or JPEG, is too
  // large, or has too few features.
  [[nodiscard]] Result<CheckedImage> Check(const std::string& object, std::string_view data) const;
  void Remember(const std::string& image_id, CheckedImage checked);
  // Check, store and remember in one: what AddObjectImage does. `features` receives the
  // number found. Errors as Check and ImageRepository::AddObjectImage.
  [[nodiscard]] Result<storage::ObjectImageRecord> Add(const std::string& object,
                                                       std::string_view data, int* features);

  // The models of the objects' stored images (objects without any contribute none).
  [[nodiscard]] Result<std::vector<std::shared_ptr<const vision::ObjectModel>>> For(
      const std::vector<std::string>& objects);
  // The objects among these that have no reference image.
  [[nodiscard]] Result<std::vector<std::string>> WithoutImages(
      const std::vector<std::string>& objects);
  // The object's first reference image (grey); empty when it has none.
  cv::Mat Picture(const std::string& object);

 private:
  struct Entry {
    std::shared_ptr<const vision::ObjectModel> model;
    cv::Mat grey;
  };
  // The cached entry of a stored image, computing it when missing; nullptr (logged) when the
  // stored image no longer decodes.
  const Entry* Load(const std::string& object, const std::string& image_id);

  storage::Database& db_;
  vision::Recogniser recogniser_;
  std::mutex mutex_;
  std::map<std::string, Entry> cache_;  // by image id
};

}  // namespace seekd::server
