#pragma once
// Draws a plan over its map with OpenCV: the map, the furniture polygons labelled, every
// candidate viewpoint, the chosen ones numbered, and the route.

#include <string>

#include "seekd/v1/locations.pb.h"
#include "seekd/v1/maps.pb.h"
#include "seekd/v1/search.pb.h"

namespace seekd::client {

// Writes a PNG to `path`. Returns an empty string on success, else what went wrong.
std::string DrawPlan(const v1::Map& map, const v1::MapImage& image,
                     const std::vector<v1::Location>& locations, const v1::SearchPlan& plan,
                     const v1::Pose2D& start, const std::string& path);

}  // namespace seekd::client
