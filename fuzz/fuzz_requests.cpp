// The request validators behind CreateLocation/UpdateLocation, PlanSearch and StartSearch.
// Input: a selector byte, then the request in the protobuf wire format, or in text format when
// it starts with '#' (the seeds are written that way).
#include <google/protobuf/text_format.h>

#include <cstdint>
#include <string>

#include "convert.hpp"
#include "seekd/maps/geojson.hpp"
#include "seekd/server/planning.hpp"

namespace {

template <typename Message>
bool Read(const std::string& bytes, Message& out) {
  if (!bytes.empty() && bytes[0] == '#') {
    return google::protobuf::TextFormat::ParseFromString(bytes.substr(bytes.find('\n') + 1), &out);
  }
  return out.ParseFromString(bytes);
}

void Location(const std::string& bytes) {
  seekd::v1::CreateLocationRequest request;
  if (!Read(bytes, request)) return;
  auto spec = seekd::server::FromProto(request.location());
  if (!spec.ok()) return;
  seekd::maps::GridInfo grid;
  grid.resolution = 0.05;
  grid.width = 200;
  grid.height = 160;
  (void)seekd::maps::ValidateLocationSpec(*spec, &grid);
}

void Plan(const std::string& bytes) {
  seekd::v1::PlanSearchRequest request;
  if (!Read(bytes, request)) return;
  auto plan = seekd::server::FromProto(request);
  if (plan.ok()) (void)seekd::server::ValidatePlanRequest(*plan);
}

void Start(const std::string& bytes) {
  seekd::v1::StartSearchRequest request;
  if (!Read(bytes, request)) return;
  auto start = seekd::server::FromProto(request);
  if (start.ok()) (void)seekd::server::ValidatePlanRequest(start->plan);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 64 * 1024) return -1;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0:
      Location(bytes);
      break;
    case 1:
      Plan(bytes);
      break;
    default:
      Start(bytes);
      break;
  }
  return 0;
}
