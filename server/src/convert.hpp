#pragma once
// Conversions between the API's messages and seekd's domain types: to_proto.cpp one way,
// from_proto.cpp the other.

#include <optional>

#include "seekd/core/status.hpp"
#include "seekd/server/executor.hpp"
#include "seekd/server/planning.hpp"
#include "seekd/server/robots.hpp"
#include "seekd/storage/records.hpp"
#include "seekd/storage/search_repository.hpp"
#include "seekd/v1/locations.pb.h"
#include "seekd/v1/maps.pb.h"
#include "seekd/v1/objects.pb.h"
#include "seekd/v1/robots.pb.h"
#include "seekd/v1/search.pb.h"

namespace seekd::server {

// Domain -> proto (to_proto.cpp).
void ToProto(const storage::MapRecord& in, v1::Map* out);
void ToProto(const storage::LocationRecord& in, v1::Location* out);
void ToProto(const storage::ObjectRecord& in, v1::Object* out);
void ToProto(const storage::PriorRecord& in, v1::Prior* out);
v1::PriorCategory ToProto(PriorCategory category);
void ToProto(const PlanRequest& request, const PlanOutcome& in, v1::SearchPlan* out);
// A plan for several robots: one share per plan, the omissions and candidates of the first.
void ToProto(const PlanRequest& request, const std::vector<PlanOutcome>& plans,
             v1::SearchPlan* out);
void ToProto(const storage::SearchRecord& in, v1::Search* out);
void ToProto(const RobotStatus& in, v1::Robot* out);

// Proto -> domain (from_proto.cpp). INVALID_ARGUMENT for an unspecified or unknown category.
[[nodiscard]] Result<PriorCategory> FromProto(v1::PriorCategory category, std::string_view object);
[[nodiscard]] Result<maps::LocationSpec> FromProto(const v1::Location& in);
// Fills defaults for zero fields. INVALID_ARGUMENT for an unknown enum value.
[[nodiscard]] Result<PlanRequest> FromProto(const v1::PlanSearchRequest& in);
[[nodiscard]] Result<StartRequest> FromProto(const v1::StartSearchRequest& in);
[[nodiscard]] Result<RecoveryOptions> FromProto(const v1::Recovery& in);
planner::LearningOptions FromProto(const v1::Learning& in);  // validated with the plan

// Page tokens are opaque to clients: "p<row>" here.
std::string MakePageToken(std::optional<std::int64_t> after_row);
// INVALID_ARGUMENT for a page size outside [0, 1000] or a token this server did not issue.
[[nodiscard]] Result<storage::PageRequest> PageFromProto(int page_size, const std::string& token);

}  // namespace seekd::server
