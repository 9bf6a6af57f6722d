#include <google/protobuf/util/time_util.h>

#include "convert.hpp"

namespace seekd::server {

v1::PriorCategory ToProto(PriorCategory category) {
  switch (category) {
    case PriorCategory::kGuaranteed: return v1::GUARANTEED;
    case PriorCategory::kLikely: return v1::LIKELY;
    case PriorCategory::kUnlikely: return v1::UNLIKELY;
    case PriorCategory::kImpossible: return v1::IMPOSSIBLE;
  }
  return v1::PRIOR_CATEGORY_UNSPECIFIED;
}

void ToProto(const storage::MapRecord& in, v1::Map* out) {
  out->set_id(in.id);
  out->set_name(in.name);
  out->set_resolution(in.info.resolution);
  out->mutable_origin()->set_x(in.info.origin_x);
  out->mutable_origin()->set_y(in.info.origin_y);
  out->mutable_origin()->set_yaw(in.info.origin_yaw);
  out->set_width(static_cast<std::uint32_t>(in.info.width));
  out->set_height(static_cast<std::uint32_t>(in.info.height));
  out->set_free_cells(in.counts.free);
  out->set_occupied_cells(in.counts.occupied);
  out->set_unknown_cells(in.counts.unknown);
  out->set_occupied_thresh(in.yaml.occupied_thresh);
  out->set_free_thresh(in.yaml.free_thresh);
  out->set_negate(in.yaml.negate);
  out->set_mode(std::string(maps::ToString(in.yaml.mode)));
  google::protobuf::Timestamp ts;
  if (google::protobuf::util::TimeUtil::FromString(in.created_at, &ts)) {
    *out->mutable_create_time() = ts;
  }
  out->set_location_count(static_cast<std::uint32_t>(in.location_count));
}

void ToProto(const storage::LocationRecord& in, v1::Location* out) {
  out->set_id(in.id);
  out->set_map_id(in.map_id);
  out->set_name(in.spec.name);
  out->set_height_m(in.spec.height_m);
  for (const auto& v : in.spec.polygon) {
    auto* p = out->add_polygon();
    p->set_x(v.x());
    p->set_y(v.y());
  }
  for (const auto& [object, category] : in.spec.priors) {
    (*out->mutable_priors())[object] = ToProto(category);
  }
}

void ToProto(const storage::ObjectRecord& in, v1::Object* out) {
  out->set_id(in.id);
  out->set_name(in.name);
}

void ToProto(const storage::PriorRecord& in, v1::Prior* out) {
  out->set_location_id(in.location_id);
  out->set_location_name(in.location_name);
  out->set_map_id(in.map_id);
  out->set_object(in.object);
  out->set_category(ToProto(in.category));
}

std::string MakePageToken(std::optional<std::int64_t> after_row) {
  return after_row ? "p" + std::to_string(*after_row) : std::string();
}

}  // namespace seekd::server
