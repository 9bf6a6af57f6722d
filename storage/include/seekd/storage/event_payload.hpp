#pragma once
// What one event of a search's log says, in seekd's own stored form: the payload column holds
// JSON {"v": 1, ...} with the keys below (snake_case; zero, empty and false values left out).
// The API's event is made from it when it is read, so renaming a field of the API changes no
// stored row; a change of this form is a new version, and a migration that converts the rows.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/storage/search_repository.hpp"

namespace seekd::storage {

inline constexpr int kEventPayloadVersion = 1;

struct EventPose {
  double x = 0, y = 0, yaw = 0;
  bool operator==(const EventPose&) const = default;
};

struct EventBox {
  double x = 0, y = 0, width = 0, height = 0;  // px from the frame's top-left corner
  bool operator==(const EventBox&) const = default;
};

struct EventDetection {
  std::string object;
  double confidence = 0;
  std::optional<Eigen::Vector2d> position;  // map frame, m
  bool accepted = false;
  std::string photo_id, reason, category;
  std::optional<EventBox> box;
  bool operator==(const EventDetection&) const = default;
};

struct EventUnsearched {
  std::string location_id, location_name, reason;
  int attempts = 0;
  bool operator==(const EventUnsearched&) const = default;
};

struct EventPayload {
  std::string kind;  // the kind column's word: STATE_CHANGED, PLAN_MADE, ..., POSE
  double elapsed_s = 0;
  std::optional<EventPose> robot_pose;
  std::string location_id, location_name;
  std::vector<EventDetection> detections;
  std::string message;
  std::optional<SearchState> state;
  int locations_done = 0, locations_total = 0;
  std::vector<std::string> found, order;
  std::string time;  // RFC 3339, UTC
  std::vector<EventUnsearched> unsearched;
  double recovery_s = 0;
  bool operator==(const EventPayload&) const = default;
};

std::string EncodeEventPayload(const EventPayload& payload);
// DATA_LOSS, naming what is wrong, when `json` is not a payload of a version this seekd knows.
[[nodiscard]] Result<EventPayload> DecodeEventPayload(std::string_view json);

}  // namespace seekd::storage
