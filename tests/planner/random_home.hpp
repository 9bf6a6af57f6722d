#pragma once
// A random home for the planner tests: one room with walls and doors, tables at random places.

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "seekd/maps/occupancy_grid.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/maps/viewpoints.hpp"

namespace seekd::planner {

// A 20 x 20 m room at 0.1 m with walls inside and `n` small tables at random places.
struct RandomHome {
  maps::OccupancyGrid grid;
  std::vector<maps::Polygon> tables;
};

inline RandomHome MakeHome(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  const int size = 200;
  maps::GridInfo info;
  info.resolution = 0.1;
  info.width = size;
  info.height = size;
  std::vector<std::int8_t> cells(static_cast<size_t>(size) * size, maps::kFree);
  auto block = [&](int c0, int r0, int c1, int r1) {
    for (int r = std::max(0, r0); r < std::min(size, r1); ++r) {
      for (int c = std::max(0, c0); c < std::min(size, c1); ++c)
        cells[static_cast<size_t>(r) * size + c] = maps::kOccupied;
    }
  };
  block(0, 0, size, 1);
  block(0, size - 1, size, size);
  block(0, 0, 1, size);
  block(size - 1, 0, size, size);
  // Two interior walls with doors.
  block(100, 0, 102, 80);
  block(100, 95, 102, 200);
  block(0, 120, 60, 122);
  block(75, 120, 200, 122);
  RandomHome home;
  for (int i = 0; i < n; ++i) {
    const double x = maps::UniformReal(rng, 1.5, 17.5), y = maps::UniformReal(rng, 1.5, 17.5);
    home.tables.push_back({{x, y}, {x + 0.8, y}, {x + 0.8, y + 0.6}, {x, y + 0.6}});
    block(static_cast<int>(x * 10), static_cast<int>(y * 10), static_cast<int>((x + 0.8) * 10),
          static_cast<int>((y + 0.6) * 10));
  }
  home.grid = maps::OccupancyGrid(info, std::move(cells));
  return home;
}

}  // namespace seekd::planner
