#include "seekd/storage/image_repository.hpp"

#include "internal.hpp"
#include "seekd/storage/records.hpp"

namespace seekd::storage {
namespace {

using internal::Count;
using internal::ForEachRow;
using internal::ResolveObject;

constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";
// The same format for a bound Unix time.
constexpr const char* kAt = "strftime('%Y-%m-%dT%H:%M:%fZ', ?, 'unixepoch')";

ObjectImageRecord ReadImage(const Statement& st) {
  return {FormatId("img", st.ColumnInt(0)),
          st.ColumnText(1),
          st.ColumnText(2),
          static_cast<int>(st.ColumnInt(3)),
          static_cast<int>(st.ColumnInt(4)),
          st.ColumnInt(5),
          st.ColumnText(6)};
}

constexpr const char* kImageSelect =
    "SELECT i.id, o.name, i.media_type, i.width, i.height, length(i.data), i.created_at "
    "FROM object_images i JOIN objects o ON o.id = i.object_id ";
constexpr const char* kImageWithDataSelect =
    "SELECT i.id, o.name, i.media_type, i.width, i.height, length(i.data), i.created_at, i.data "
    "FROM object_images i JOIN objects o ON o.id = i.object_id ";

}  // namespace

Result<ObjectImageRecord> ImageRepository::AddObjectImage(std::string_view object,
                                                          std::string_view media_type, int width,
                                                          int height, std::string_view data,
                                                          int max_per_object) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto object_row, ResolveObject(db_, object));
  SEEKD_ASSIGN_OR_RETURN(
      const int images,
      Count(db_, "SELECT COUNT(*) FROM object_images WHERE object_id = ?", object_row));
  if (images >= max_per_object) {
    return Status::ResourceExhausted("object '" + std::string(object) + "' has " +
                                     std::to_string(max_per_object) +
                                     " reference images already; delete one first");
  }
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db_.Prepare(std::string("INSERT INTO object_images(object_id, media_type, width, "
                                       "height, data, created_at) VALUES (?, ?, ?, ?, ?, ") +
                           kNow + ")"));
  st.Bind(1, object_row).Bind(2, media_type).Bind(3, std::int64_t{width});
  st.Bind(4, std::int64_t{height}).BindBlob(5, data);
  SEEKD_RETURN_IF_ERROR(st.Run());
  SEEKD_ASSIGN_OR_RETURN(auto read, db_.Prepare(std::string(kImageSelect) + "WHERE i.id = ?"));
  read.Bind(1, db_.LastInsertId());
  if (auto r = read.Step(); !r.ok()) return r.status();
  ObjectImageRecord record = ReadImage(read);
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return record;
}

Result<std::vector<ObjectImageRecord>> ImageRepository::ListObjectImages(std::string_view object) {
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto object_row, ResolveObject(db_, object));
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db_.Prepare(std::string(kImageSelect) + "WHERE i.object_id = ? ORDER BY i.id"));
  st.Bind(1, object_row);
  std::vector<ObjectImageRecord> out;
  SEEKD_RETURN_IF_ERROR(
      ForEachRow(st, [&](const Statement& row) { out.push_back(ReadImage(row)); }));
  return out;
}

Status ImageRepository::DeleteObjectImage(std::string_view image_id) {
  const auto row = ParseId("img", image_id);
  const Status missing = Status::NotFound("no reference image " + Quoted(image_id) +
                                          " (seekctl object image list OBJECT shows them)");
  if (!row) return missing;
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(auto st, db_.Prepare("DELETE FROM object_images WHERE id = ?"));
  st.Bind(1, *row);
  SEEKD_RETURN_IF_ERROR(st.Run());
  if (db_.Changes() == 0) return missing;
  return tx.Commit();
}

Result<ObjectImage> ImageRepository::GetObjectImage(std::string_view image_id) {
  const auto row = ParseId("img", image_id);
  const Status missing = Status::NotFound("no reference image " + Quoted(image_id));
  if (!row) return missing;
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(auto st,
                         db_.Prepare(std::string(kImageWithDataSelect) + "WHERE i.id = ?"));
  st.Bind(1, *row);
  SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
  if (!found) return missing;
  return ObjectImage{ReadImage(st), st.ColumnBlob(7)};
}

Result<std::string> ImageRepository::AddPhoto(std::string_view search_id, std::string_view object,
                                              std::string_view jpeg, double taken_at_s) {
  const auto search_row = ParseId("search", search_id);
  if (!search_row) return Status::NotFound("no search " + Quoted(search_id));
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(
      auto st,
      db_.Prepare(
          std::string(
              "INSERT INTO detection_photos(search_id, object, jpeg, created_at) VALUES (?, ?, "
              "?, ") +
          kAt + ")"));
  st.Bind(1, *search_row).Bind(2, object).BindBlob(3, jpeg).Bind(4, taken_at_s);
  if (Status s = st.Run(); !s.ok()) {
    if (s.code() == StatusCode::kFailedPrecondition ||
        s.message().find("FOREIGN KEY") != std::string::npos)
      return Status::NotFound("no search " + Quoted(search_id));
    return s;
  }
  const std::int64_t photo = db_.LastInsertId();
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return FormatId("photo", photo);
}

Result<int> ImageRepository::DeletePhotosBefore(double cutoff_s) {
  Transaction tx(db_);
  SEEKD_RETURN_IF_ERROR(tx.begin_status());
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db_.Prepare(std::string("DELETE FROM detection_photos WHERE created_at < ") + kAt));
  st.Bind(1, cutoff_s);
  SEEKD_RETURN_IF_ERROR(st.Run());
  const int deleted = db_.Changes();
  SEEKD_RETURN_IF_ERROR(tx.Commit());
  return deleted;
}

Result<PhotoRecord> ImageRepository::GetPhoto(std::string_view photo_id) {
  const Status missing = Status::NotFound("no photo " + Quoted(photo_id));
  const auto row = ParseId("photo", photo_id);
  if (!row) return missing;
  auto read = db_.Read();
  SEEKD_ASSIGN_OR_RETURN(
      auto st, db_.Prepare("SELECT search_id, object, jpeg FROM detection_photos WHERE id = ?"));
  st.Bind(1, *row);
  SEEKD_ASSIGN_OR_RETURN(auto found, st.Step());
  if (!found) return missing;
  return PhotoRecord{std::string(photo_id), FormatId("search", st.ColumnInt(0)), st.ColumnText(1),
                     st.ColumnBlob(2)};
}

}  // namespace seekd::storage
