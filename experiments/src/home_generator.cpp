#include "seekd/experiments/home_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>

#include "seekd/maps/costmap.hpp"
#include "seekd/maps/polygon.hpp"
#include "seekd/maps/viewpoints.hpp"

namespace seekd::experiments {
namespace {

constexpr double kWall = 0.1;         // m
constexpr double kDoor = 1.0;         // m, wide enough for the 0.25 m robot with room to spare
constexpr double kPassage = 0.75;     // m kept free between pieces of furniture
constexpr double kDoorKeepOut = 1.2;  // m from a door's centre to any furniture

constexpr std::array<const char*, 10> kObjects = {"glasses", "keys",      "phone", "remote",
                                                  "cup",     "wallet",    "book",  "medicine",
                                                  "charger", "headphones"};

struct Kind {
  const char* name;
  double length_min, length_max;  // along the wall, m
  double depth_min, depth_max;    // m
  double height_m;
};
constexpr std::array<Kind, 9> kKinds = {{
    {"table", 0.8, 1.6, 0.6, 1.0, 0.75},
    {"sofa", 1.6, 2.2, 0.8, 0.95, 0.45},
    {"shelf", 0.8, 1.6, 0.3, 0.45, 1.8},
    {"bed", 1.9, 2.1, 1.0, 1.6, 0.5},
    {"desk", 1.0, 1.4, 0.6, 0.8, 0.75},
    {"cabinet", 0.6, 1.2, 0.4, 0.6, 0.9},
    {"nightstand", 0.4, 0.55, 0.4, 0.5, 0.55},
    {"counter", 1.5, 2.5, 0.6, 0.65, 0.9},
    {"armchair", 0.75, 0.9, 0.75, 0.9, 0.45},
}};

struct Rect {
  Eigen::Vector2d lo, hi;
  bool Contains(const Eigen::Vector2d& p) const {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
  }
  Rect Grown(double m) const { return {lo.array() - m, hi.array() + m}; }
  bool Overlaps(const Rect& o) const {
    return lo.x() < o.hi.x() && o.lo.x() < hi.x() && lo.y() < o.hi.y() && o.lo.y() < hi.y();
  }
  double DistanceTo(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = (lo - p).cwiseMax(p - hi).cwiseMax(Eigen::Vector2d::Zero());
    return d.norm();
  }
};

struct Piece {
  std::string name;
  maps::Polygon polygon;
  Rect bounds;
  double height_m = 0;
};

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return maps::UniformReal(rng, lo, hi);
}
int UniformInt(std::mt19937_64& rng, int lo, int hi) {  // [lo, hi]
  return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}
double Snap(double v, double resolution) { return std::round(v / resolution) * resolution; }

Rect BoundsOf(const maps::Polygon& p) {
  Rect r{p.front(), p.front()};
  for (const auto& v : p) {
    r.lo = r.lo.cwiseMin(v);
    r.hi = r.hi.cwiseMax(v);
  }
  return r;
}

// A rectangle of length x depth centred at c, turned by yaw, counter-clockwise.
maps::Polygon RectanglePolygon(const Eigen::Vector2d& c, double length, double depth, double yaw) {
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), v(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d a = u * (length / 2), b = v * (depth / 2);
  return {c - a - b, c + a - b, c + a + b, c - a + b};
}

// Free cells are the rooms and doors, then furniture is drawn over them.
maps::OccupancyGrid Rasterise(const maps::GridInfo& info, const std::vector<Rect>& free_rects,
                              const std::vector<Piece>& pieces) {
  std::vector<std::int8_t> cells(static_cast<size_t>(info.width) * info.height, maps::kOccupied);
  for (int row = 0; row < info.height; ++row) {
    for (int col = 0; col < info.width; ++col) {
      const Eigen::Vector2d p = info.CellCentre(col, row);
      bool free = std::any_of(free_rects.begin(), free_rects.end(),
                              [&](const Rect& r) { return r.Contains(p); });
      if (free) {
        for (const auto& piece : pieces) {
          if (piece.bounds.Contains(p) && maps::ContainsEvenOdd(piece.polygon, p)) {
            free = false;
            break;
          }
        }
      }
      cells[static_cast<size_t>(row) * info.width + col] = free ? maps::kFree : maps::kOccupied;
    }
  }
  return maps::OccupancyGrid(info, std::move(cells));
}

std::string Pgm(const maps::OccupancyGrid& grid, const std::string& name) {
  std::string out = "P5\n# seekd generated home " + name + "\n" + std::to_string(grid.width()) +
                    " " + std::to_string(grid.height()) + "\n255\n";
  out.reserve(out.size() + static_cast<size_t>(grid.width()) * grid.height());
  for (int row = grid.height() - 1; row >= 0; --row) {  // the image's top row first
    for (int col = 0; col < grid.width(); ++col) {
      out.push_back(static_cast<char>(grid.at(col, row) == maps::kFree ? 254 : 0));
    }
  }
  return out;
}

}  // namespace

Result<HomeOptions> HomeLayout(const std::string& name) {
  HomeOptions o;
  if (name == "small") return o;
  if (name == "medium") {
    o.rooms_x = o.rooms_y = 3;
    return o;
  }
  if (name == "large") {
    o.rooms_x = o.rooms_y = 5;
    o.objects = 8;
    return o;
  }
  if (name == "hall") {
    o.rooms_x = o.rooms_y = 1;
    o.room_min_m = 20;
    o.room_max_m = 24;
    o.furniture_min = 14;
    o.furniture_max = 20;
    o.objects = 8;
    return o;
  }
  return Status::InvalidArgument("unknown home layout '" + name +
                                 "' (small, medium, large or hall)");
}

Result<GeneratedHome> GenerateHome(const HomeOptions& o, const std::string& name) {
  if (o.rooms_x < 1 || o.rooms_y < 1 || o.rooms_x * o.rooms_y > 100)
    return Status::InvalidArgument("rooms: 1 to 100 in all");
  if (!(o.room_min_m >= 2.5) || !(o.room_max_m >= o.room_min_m) || o.room_max_m > 60)
    return Status::InvalidArgument("room size: 2.5 <= min <= max <= 60 m");
  if (o.furniture_min < 0 || o.furniture_max < o.furniture_min || o.furniture_max > 40)
    return Status::InvalidArgument("furniture per room: 0 <= min <= max <= 40");
  if (o.objects < 1 || o.objects > static_cast<int>(kObjects.size()))
    return Status::InvalidArgument("objects: 1 to 10");
  if (o.targets_min < 1 || o.targets_max < o.targets_min || o.targets_max > o.objects)
    return Status::InvalidArgument("targets: 1 <= min <= max <= objects");
  if (!(o.resolution_m >= 0.01 && o.resolution_m <= 0.1))
    return Status::InvalidArgument("resolution: 0.01 to 0.1 m");
  if (!(o.extra_door_probability >= 0 && o.extra_door_probability <= 1))
    return Status::InvalidArgument("extra door probability: 0 to 1");

  std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
  const double res = o.resolution_m;

  // Rooms: column widths and row heights, walls between.
  std::vector<double> x0(o.rooms_x), w(o.rooms_x), y0(o.rooms_y), h(o.rooms_y);
  double x = kWall, y = kWall;
  for (int i = 0; i < o.rooms_x; ++i) {
    w[i] = Snap(Uniform(rng, o.room_min_m, o.room_max_m), res);
    x0[i] = x;
    x += w[i] + kWall;
  }
  for (int j = 0; j < o.rooms_y; ++j) {
    h[j] = Snap(Uniform(rng, o.room_min_m, o.room_max_m), res);
    y0[j] = y;
    y += h[j] + kWall;
  }
  maps::GridInfo info;
  info.resolution = res;
  info.width = static_cast<int>(std::lround(x / res));
  info.height = static_cast<int>(std::lround(y / res));
  auto room = [&](int i, int j) { return Rect{{x0[i], y0[j]}, {x0[i] + w[i], y0[j] + h[j]}}; };
  std::vector<Rect> free_rects;
  for (int j = 0; j < o.rooms_y; ++j)
    for (int i = 0; i < o.rooms_x; ++i) free_rects.push_back(room(i, j));

  // Doors: a random spanning tree of the room grid, then extra doors.
  struct Wall {
    int a, b;  // room indices j * rooms_x + i
    bool vertical;
  };
  std::vector<Wall> walls;
  for (int j = 0; j < o.rooms_y; ++j) {
    for (int i = 0; i < o.rooms_x; ++i) {
      if (i + 1 < o.rooms_x) walls.push_back({j * o.rooms_x + i, j * o.rooms_x + i + 1, true});
      if (j + 1 < o.rooms_y) walls.push_back({j * o.rooms_x + i, (j + 1) * o.rooms_x + i, false});
    }
  }
  std::shuffle(walls.begin(), walls.end(), rng);
  std::vector<int> parent(static_cast<size_t>(o.rooms_x) * o.rooms_y);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<Eigen::Vector2d> doors;
  for (const Wall& wall : walls) {
    const bool joins = find(wall.a) != find(wall.b);
    const bool extra = Uniform(rng, 0, 1) < o.extra_door_probability;
    if (!joins && !extra) continue;
    if (joins) parent[find(wall.a)] = find(wall.b);
    const int ai = wall.a % o.rooms_x, aj = wall.a / o.rooms_x;
    if (wall.vertical) {  // between (ai, aj) and (ai + 1, aj)
      const double xw = x0[ai] + w[ai];
      const double cy =
          Snap(Uniform(rng, y0[aj] + 0.4 + kDoor / 2, y0[aj] + h[aj] - 0.4 - kDoor / 2), res);
      free_rects.push_back({{xw - res, cy - kDoor / 2}, {xw + kWall + res, cy + kDoor / 2}});
      doors.emplace_back(xw + kWall / 2, cy);
    } else {  // between (ai, aj) and (ai, aj + 1)
      const double yw = y0[aj] + h[aj];
      const double cx =
          Snap(Uniform(rng, x0[ai] + 0.4 + kDoor / 2, x0[ai] + w[ai] - 0.4 - kDoor / 2), res);
      free_rects.push_back({{cx - kDoor / 2, yw - res}, {cx + kDoor / 2, yw + kWall + res}});
      doors.emplace_back(cx, yw + kWall / 2);
    }
  }

  // The start: somewhere in a room, clear of the walls.
  const int start_room = UniformInt(rng, 0, o.rooms_x * o.rooms_y - 1);
  const Rect sr = room(start_room % o.rooms_x, start_room / o.rooms_x);
  const Eigen::Vector2d start(Uniform(rng, sr.lo.x() + 0.6, sr.hi.x() - 0.6),
                              Uniform(rng, sr.lo.y() + 0.6, sr.hi.y() - 0.6));

  // Furniture, room by room: against a wall (long side along it) or free-standing, kept apart
  // so that the robot passes between pieces, and away from doors and the start.
  std::vector<Piece> pieces;
  std::array<int, kKinds.size()> counts{};
  for (int j = 0; j < o.rooms_y; ++j) {
    for (int i = 0; i < o.rooms_x; ++i) {
      const Rect r = room(i, j);
      const int n = UniformInt(rng, o.furniture_min, o.furniture_max);
      for (int k = 0, placed = 0; placed < n && k < 60 * n; ++k) {
        const size_t kind_index = rng() % kKinds.size();
        const Kind& kind = kKinds[kind_index];
        const double length = Snap(Uniform(rng, kind.length_min, kind.length_max), res);
        const double depth = Snap(Uniform(rng, kind.depth_min, kind.depth_max), res);
        maps::Polygon polygon;
        if (Uniform(rng, 0, 1) < 0.7) {
          const int side = UniformInt(rng, 0, 3);  // 0 south, 1 east, 2 north, 3 west
          const bool horizontal = side % 2 == 0;
          const double span = horizontal ? r.hi.x() - r.lo.x() : r.hi.y() - r.lo.y();
          if (span < length + 0.1) continue;
          const double along = Uniform(rng, length / 2 + 0.05, span - length / 2 - 0.05);
          const double off = depth / 2 + 0.02;
          Eigen::Vector2d c;
          switch (side) {
            case 0:
              c = {r.lo.x() + along, r.lo.y() + off};
              break;
            case 1:
              c = {r.hi.x() - off, r.lo.y() + along};
              break;
            case 2:
              c = {r.lo.x() + along, r.hi.y() - off};
              break;
            default:
              c = {r.lo.x() + off, r.lo.y() + along};
              break;
          }
          polygon = RectanglePolygon(c, length, depth, horizontal ? 0.0 : M_PI / 2);
        } else {
          const double margin = kPassage + std::max(length, depth) / 2;
          if (r.hi.x() - r.lo.x() < 2 * margin || r.hi.y() - r.lo.y() < 2 * margin) continue;
          const Eigen::Vector2d c(Uniform(rng, r.lo.x() + margin, r.hi.x() - margin),
                                  Uniform(rng, r.lo.y() + margin, r.hi.y() - margin));
          polygon = RectanglePolygon(c, length, depth, Uniform(rng, 0, M_PI));
        }
        const Rect bounds = BoundsOf(polygon);
        bool ok = bounds.lo.x() >= r.lo.x() && bounds.lo.y() >= r.lo.y() &&
                  bounds.hi.x() <= r.hi.x() && bounds.hi.y() <= r.hi.y() &&
                  bounds.DistanceTo(start) > 0.8;
        for (const auto& d : doors) ok = ok && bounds.DistanceTo(d) > kDoorKeepOut;
        for (const auto& p : pieces) ok = ok && !bounds.Grown(kPassage).Overlaps(p.bounds);
        if (!ok) continue;
        Piece piece;
        piece.name = std::string(kind.name) + " " + std::to_string(++counts[kind_index]);
        piece.polygon = std::move(polygon);
        piece.bounds = bounds;
        piece.height_m = kind.height_m;
        pieces.push_back(std::move(piece));
        ++placed;
      }
    }
  }

  // Keep only furniture the robot can look at from the start; drawing it may wall off others,
  // so repeat until nothing changes.
  maps::OccupancyGrid grid;
  for (bool changed = true; changed;) {
    grid = Rasterise(info, free_rects, pieces);
    const maps::Costmap costmap(grid);
    const auto cell = costmap.CellAt(start);
    if (!cell || !costmap.IsFree(*cell)) return Status::Internal("generated start is blocked");
    const std::int32_t component = costmap.Components()[costmap.Index(*cell)];
    maps::ViewpointOptions vo;
    vo.candidates = 1;
    std::mt19937_64 check_rng(o.seed);
    const size_t before = pieces.size();
    std::erase_if(pieces, [&](const Piece& p) {
      return maps::GenerateViewpoints(p.polygon, costmap, component, vo, check_rng).empty();
    });
    changed = pieces.size() != before;
  }
  if (pieces.empty()) return Status::Internal("generated home has no furniture");

  GeneratedHome home;
  home.name = name;
  home.start = {start.x(), start.y(), Uniform(rng, -M_PI, M_PI)};

  // Priors and where each object really is.
  std::vector<std::string> objects(kObjects.begin(), kObjects.begin() + o.objects);
  for (const auto& p : pieces) {
    maps::LocationSpec spec;
    spec.name = p.name;
    spec.polygon = p.polygon;
    spec.height_m = p.height_m;
    home.locations.push_back(std::move(spec));
  }
  constexpr std::array<double, 4> kCategoryOdds = {0.35, 0.35, 0.22, 0.08};  // by value 0..3
  constexpr std::array<double, 4> kWeight = {0.0, 0.2, 0.6, 1.0};
  for (const auto& object : objects) {
    std::vector<double> weights;
    for (auto& spec : home.locations) {
      const double u = Uniform(rng, 0, 1);
      int c = 0;
      for (double acc = kCategoryOdds[0]; c < 3 && u >= acc; acc += kCategoryOdds[++c]) {
      }
      spec.priors[object] = static_cast<PriorCategory>(c);
      weights.push_back(kWeight[c]);
    }
    if (std::all_of(weights.begin(), weights.end(), [](double v) { return v == 0; })) {
      const size_t k = rng() % home.locations.size();
      home.locations[k].priors[object] = PriorCategory::kUnlikely;
      weights[k] = kWeight[1];
    }
    std::discrete_distribution<size_t> pick(weights.begin(), weights.end());
    const size_t at = pick(rng);
    const Piece& piece = pieces[at];
    const Eigen::Vector2d c = maps::Centroid(piece.polygon);
    const Eigen::Vector2d half = (piece.bounds.hi - piece.bounds.lo) * 0.15;
    Eigen::Vector2d xy(c.x() + Uniform(rng, -half.x(), half.x()),
                       c.y() + Uniform(rng, -half.y(), half.y()));
    if (!maps::ContainsEvenOdd(piece.polygon, xy)) xy = c;
    home.truth.push_back({object, piece.name, xy});
  }
  std::vector<std::string> shuffled = objects;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  shuffled.resize(UniformInt(rng, o.targets_min, o.targets_max));
  home.targets = std::move(shuffled);

  // The map as map_server files, decoded by the importer clients use.
  home.image = Pgm(grid, name);
  char yaml[256];
  std::snprintf(yaml, sizeof yaml,
                "image: %s.pgm\nresolution: %.3f\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
                name.c_str(), res);
  home.yaml_text = yaml;
  SEEKD_ASSIGN_OR_RETURN(auto parsed, maps::ParseMapYaml(home.yaml_text));
  home.yaml = parsed;
  SEEKD_ASSIGN_OR_RETURN(auto decoded, maps::DecodeMapImage(home.yaml, home.image));
  home.grid = std::move(decoded);
  for (const auto& spec : home.locations) {
    if (Status s = maps::ValidateLocationSpec(spec, &home.grid.info()); !s.ok()) return s;
  }
  return home;
}

}  // namespace seekd::experiments
