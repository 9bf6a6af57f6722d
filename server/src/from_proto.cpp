#include <charconv>

#include "convert.hpp"

namespace seekd::server {

Result<PriorCategory> FromProto(v1::PriorCategory category, std::string_view object) {
  switch (category) {
    case v1::GUARANTEED: return PriorCategory::kGuaranteed;
    case v1::LIKELY: return PriorCategory::kLikely;
    case v1::UNLIKELY: return PriorCategory::kUnlikely;
    case v1::IMPOSSIBLE: return PriorCategory::kImpossible;
    default: break;
  }
  return Status::InvalidArgument("prior for '" + std::string(object) +
                                 "' needs a category: GUARANTEED, LIKELY, UNLIKELY or IMPOSSIBLE");
}

Result<maps::LocationSpec> FromProto(const v1::Location& in) {
  maps::LocationSpec spec;
  spec.name = in.name();
  spec.height_m = in.height_m();
  maps::Polygon polygon;
  for (const auto& p : in.polygon()) polygon.emplace_back(p.x(), p.y());
  spec.polygon = maps::Normalised(std::move(polygon));
  for (const auto& [object, category] : in.priors()) {
    auto c = FromProto(category, object);
    if (!c.ok()) return c.status();
    spec.priors[object] = *c;
  }
  return spec;
}

Result<storage::PageRequest> PageFromProto(int page_size, const std::string& token) {
  if (page_size < 0 || page_size > 1000) {
    return Status::InvalidArgument("page_size must lie in [0, 1000] (0 means 50), got " +
                                   std::to_string(page_size));
  }
  storage::PageRequest page;
  page.limit = page_size == 0 ? 50 : page_size;
  if (!token.empty()) {
    std::int64_t row = 0;
    const char* begin = token.data() + 1;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(begin, end, row);
    if (token[0] != 'p' || ec != std::errc() || ptr != end || row < 0) {
      return Status::InvalidArgument("page_token is not one this server issued");
    }
    page.after_row = row;
  }
  return page;
}

}  // namespace seekd::server
