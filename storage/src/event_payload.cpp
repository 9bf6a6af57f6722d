#include "seekd/storage/event_payload.hpp"

#include <nlohmann/json.hpp>

namespace seekd::storage {
namespace {

using nlohmann::json;

// Sets j[key] unless `value` is its type's zero: stored rows stay as small as the API's JSON.
template <typename T>
void Put(json& j, const char* key, const T& value) {
  if (value != T{}) j[key] = value;
}

json ToJson(const EventDetection& d) {
  json j = json::object();
  Put(j, "object", d.object);
  Put(j, "confidence", d.confidence);
  if (d.position) j["position"] = {{"x", d.position->x()}, {"y", d.position->y()}};
  Put(j, "accepted", d.accepted);
  Put(j, "photo_id", d.photo_id);
  Put(j, "reason", d.reason);
  Put(j, "category", d.category);
  Put(j, "level", d.level);
  if (d.box) {
    j["box"] = {
        {"x", d.box->x}, {"y", d.box->y}, {"width", d.box->width}, {"height", d.box->height}};
  }
  return j;
}

json ToJson(const EventUnsearched& u) {
  json j = json::object();
  Put(j, "location_id", u.location_id);
  Put(j, "location_name", u.location_name);
  Put(j, "reason", u.reason);
  Put(j, "attempts", u.attempts);
  return j;
}

template <typename T>
T Get(const json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? T{} : it->get<T>();
}

EventDetection DetectionOf(const json& j) {
  EventDetection d;
  d.object = Get<std::string>(j, "object");
  d.confidence = Get<double>(j, "confidence");
  if (const auto p = j.find("position"); p != j.end() && p->is_object())
    d.position = Eigen::Vector2d(Get<double>(*p, "x"), Get<double>(*p, "y"));
  d.accepted = Get<bool>(j, "accepted");
  d.photo_id = Get<std::string>(j, "photo_id");
  d.reason = Get<std::string>(j, "reason");
  d.category = Get<std::string>(j, "category");
  d.level = Get<std::string>(j, "level");
  if (const auto b = j.find("box"); b != j.end() && b->is_object()) {
    d.box = EventBox{Get<double>(*b, "x"), Get<double>(*b, "y"), Get<double>(*b, "width"),
                     Get<double>(*b, "height")};
  }
  return d;
}

EventUnsearched UnsearchedOf(const json& j) {
  return {Get<std::string>(j, "location_id"), Get<std::string>(j, "location_name"),
          Get<std::string>(j, "reason"), Get<int>(j, "attempts")};
}

// The version 1 keys of `j` into a payload; json's type errors for a value of the wrong type.
SearchEvent PayloadOf(const json& j) {
  SearchEvent p;
  if (const auto kind = Get<std::string>(j, "kind"); !kind.empty()) {
    const auto known = ParseEventKind(kind);
    if (!known) throw std::invalid_argument("unknown kind '" + kind + "'");
    p.kind = *known;
  }
  p.elapsed_s = Get<double>(j, "elapsed_s");
  if (const auto r = j.find("robot_pose"); r != j.end() && r->is_object())
    p.robot_pose = Pose2D{Get<double>(*r, "x"), Get<double>(*r, "y"), Get<double>(*r, "yaw")};
  p.location_id = Get<std::string>(j, "location_id");
  p.location_name = Get<std::string>(j, "location_name");
  for (const auto& d : Get<json>(j, "detections")) p.detections.push_back(DetectionOf(d));
  p.message = Get<std::string>(j, "message");
  if (const auto state = Get<std::string>(j, "state"); !state.empty()) {
    p.state = ParseSearchState(state);
    if (!p.state) throw std::invalid_argument("unknown state '" + state + "'");
  }
  p.locations_done = Get<int>(j, "locations_done");
  p.locations_total = Get<int>(j, "locations_total");
  p.found = Get<std::vector<std::string>>(j, "found");
  p.order = Get<std::vector<std::string>>(j, "order");
  p.time = Get<std::string>(j, "time");
  for (const auto& u : Get<json>(j, "unsearched")) p.unsearched.push_back(UnsearchedOf(u));
  p.recovery_s = Get<double>(j, "recovery_s");
  p.robot = Get<std::string>(j, "robot");
  return p;
}

}  // namespace

std::string EncodeEventPayload(const SearchEvent& p) {
  json j = {{"v", kEventPayloadVersion}};
  Put(j, "kind", std::string(ToString(p.kind)));
  Put(j, "elapsed_s", p.elapsed_s);
  if (p.robot_pose) {
    j["robot_pose"] = {{"x", p.robot_pose->x}, {"y", p.robot_pose->y}, {"yaw", p.robot_pose->yaw}};
  }
  Put(j, "location_id", p.location_id);
  Put(j, "location_name", p.location_name);
  for (const auto& d : p.detections) j["detections"].push_back(ToJson(d));
  Put(j, "message", p.message);
  if (p.state) j["state"] = std::string(ToString(*p.state));
  Put(j, "locations_done", p.locations_done);
  Put(j, "locations_total", p.locations_total);
  Put(j, "found", p.found);
  Put(j, "order", p.order);
  Put(j, "time", p.time);
  for (const auto& u : p.unsearched) j["unsearched"].push_back(ToJson(u));
  Put(j, "recovery_s", p.recovery_s);
  Put(j, "robot", p.robot);
  return j.dump();
}

Result<SearchEvent> DecodeEventPayload(std::string_view text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    return Status(StatusCode::kDataLoss, "a stored event is not a JSON object");
  }
  const auto version = j.find("v");
  if (version == j.end() || !version->is_number_integer() || *version != kEventPayloadVersion) {
    return Status(StatusCode::kDataLoss,
                  "a stored event has payload version " +
                      (version == j.end() ? std::string("none") : version->dump()) +
                      "; this seekd reads version " + std::to_string(kEventPayloadVersion));
  }
  try {
    return PayloadOf(j);
  } catch (const std::exception& e) {
    return Status(StatusCode::kDataLoss, std::string("a stored event does not read: ") + e.what());
  }
}

}  // namespace seekd::storage
