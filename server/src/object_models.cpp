#include "seekd/server/object_models.hpp"

#include <spdlog/spdlog.h>

#include "seekd/storage/image_repository.hpp"

namespace seekd::server {

Result<CheckedImage> ObjectModels::Check(const std::string& object, std::string_view data) const {
  if (data.size() > kMaxImageBytes) {
    return Status::InvalidArgument("the image has " + std::to_string(data.size()) +
                                   " bytes; at most " + std::to_string(kMaxImageBytes) +
                                   " are accepted");
  }
  SEEKD_ASSIGN_OR_RETURN(auto grey, vision::DecodeGrey(data, kMaxImagePixels));
  SEEKD_ASSIGN_OR_RETURN(auto model, recogniser_.Model(object, "", grey));
  const bool png = data.substr(0, 4) == "\x89PNG";
  return CheckedImage{png ? "image/png" : "image/jpeg", grey, std::move(model)};
}

void ObjectModels::Remember(const std::string& image_id, CheckedImage checked) {
  checked.model.image_id = image_id;
  std::scoped_lock lock(mutex_);
  cache_[image_id] = {std::make_shared<const vision::ObjectModel>(std::move(checked.model)),
                      checked.grey};
}

Result<storage::ObjectImageRecord> ObjectModels::Add(const std::string& object,
                                                      std::string_view data, int* features) {
  auto checked = Check(object, data);
  if (!checked.ok()) return checked.status().WithPrefix("reference image");
  if (features) *features = static_cast<int>(checked->model.keypoints.size());
  SEEKD_ASSIGN_OR_RETURN(auto record, storage::ImageRepository(db_).AddObjectImage(
                                          object, checked->media_type, checked->grey.cols,
                                          checked->grey.rows, data, kMaxImagesPerObject));
  Remember(record.id, std::move(checked).value());
  return record;
}

const ObjectModels::Entry* ObjectModels::Load(const std::string& object,
                                              const std::string& image_id) {
  if (auto it = cache_.find(image_id); it != cache_.end()) return &it->second;
  auto image = storage::ImageRepository(db_).GetObjectImage(image_id);
  if (!image.ok()) return nullptr;
  auto checked = Check(object, image->data);
  if (!checked.ok()) {
    SPDLOG_WARN("object {}: reference image {} skipped: {}", object, image_id,
                checked.status().message());
    return nullptr;
  }
  checked->model.image_id = image_id;
  auto& entry = cache_[image_id];
  entry = {std::make_shared<const vision::ObjectModel>(std::move(checked->model)), checked->grey};
  SPDLOG_INFO("object {}: features of reference image {} computed ({} keypoints)", object, image_id,
              entry.model->keypoints.size());
  return &entry;
}

Result<std::vector<std::shared_ptr<const vision::ObjectModel>>> ObjectModels::For(
    const std::vector<std::string>& objects) {
  std::vector<std::shared_ptr<const vision::ObjectModel>> out;
  storage::ImageRepository images(db_);
  std::scoped_lock lock(mutex_);
  for (const auto& object : objects) {
    auto listed = images.ListObjectImages(object);
    if (!listed.ok()) {
      if (listed.status().code() == StatusCode::kNotFound) continue;
      return listed.status();
    }
    for (const auto& record : *listed) {
      if (const Entry* e = Load(object, record.id)) out.push_back(e->model);
    }
  }
  return out;
}

Result<std::vector<std::string>> ObjectModels::WithoutImages(
    const std::vector<std::string>& objects) {
  std::vector<std::string> out;
  storage::ImageRepository images(db_);
  for (const auto& object : objects) {
    auto listed = images.ListObjectImages(object);
    if (!listed.ok() && listed.status().code() != StatusCode::kNotFound) return listed.status();
    if (!listed.ok() || listed->empty()) out.push_back(object);
  }
  return out;
}

cv::Mat ObjectModels::Picture(const std::string& object) {
  auto listed = storage::ImageRepository(db_).ListObjectImages(object);
  if (!listed.ok() || listed->empty()) return {};
  std::scoped_lock lock(mutex_);
  const Entry* e = Load(object, listed->front().id);
  return e ? e->grey : cv::Mat();
}

}  // namespace seekd::server
