#include "seekd/experiments/home_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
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

Status CheckOptions(const HomeOptions& o) {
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
  return Status::Ok();
}

// The rooms (a grid of them, walls between), the doors between them and the free space.
struct Layout {
  std::vector<double> x0, w, y0, h;  // the rooms' columns and rows, m
  maps::GridInfo info;
  std::vector<Rect> free_rects;
  std::vector<Eigen::Vector2d> doors;
  Rect Room(int i, int j) const { return {{x0[i], y0[j]}, {x0[i] + w[i], y0[j] + h[j]}}; }
};

// Rooms: column widths and row heights, walls between.
Layout PlanRooms(const HomeOptions& o, std::mt19937_64& rng) {
  const double res = o.resolution_m;
  Layout l{std::vector<double>(o.rooms_x),
           std::vector<double>(o.rooms_x),
           std::vector<double>(o.rooms_y),
           std::vector<double>(o.rooms_y),
           {},
           {},
           {}};
  double x = kWall, y = kWall;
  for (int i = 0; i < o.rooms_x; ++i) {
    l.w[i] = Snap(Uniform(rng, o.room_min_m, o.room_max_m), res);
    l.x0[i] = x;
    x += l.w[i] + kWall;
  }
  for (int j = 0; j < o.rooms_y; ++j) {
    l.h[j] = Snap(Uniform(rng, o.room_min_m, o.room_max_m), res);
    l.y0[j] = y;
    y += l.h[j] + kWall;
  }
  l.info.resolution = res;
  l.info.width = static_cast<int>(std::lround(x / res));
  l.info.height = static_cast<int>(std::lround(y / res));
  for (int j = 0; j < o.rooms_y; ++j)
    for (int i = 0; i < o.rooms_x; ++i) l.free_rects.push_back(l.Room(i, j));
  return l;
}

struct Wall {
  int a, b;  // room indices j * rooms_x + i
  bool vertical;
};

// A door through `wall`, at a random place along it.
void CutDoor(const HomeOptions& o, const Wall& wall, std::mt19937_64& rng, Layout& l) {
  const double res = o.resolution_m;
  const int ai = wall.a % o.rooms_x, aj = wall.a / o.rooms_x;
  if (wall.vertical) {  // between (ai, aj) and (ai + 1, aj)
    const double xw = l.x0[ai] + l.w[ai];
    const double cy =
        Snap(Uniform(rng, l.y0[aj] + 0.4 + kDoor / 2, l.y0[aj] + l.h[aj] - 0.4 - kDoor / 2), res);
    l.free_rects.push_back({{xw - res, cy - kDoor / 2}, {xw + kWall + res, cy + kDoor / 2}});
    l.doors.emplace_back(xw + kWall / 2, cy);
  } else {  // between (ai, aj) and (ai, aj + 1)
    const double yw = l.y0[aj] + l.h[aj];
    const double cx =
        Snap(Uniform(rng, l.x0[ai] + 0.4 + kDoor / 2, l.x0[ai] + l.w[ai] - 0.4 - kDoor / 2), res);
    l.free_rects.push_back({{cx - kDoor / 2, yw - res}, {cx + kDoor / 2, yw + kWall + res}});
    l.doors.emplace_back(cx, yw + kWall / 2);
  }
}

// Doors: a random spanning tree of the room grid, then extra doors.
void CutDoors(const HomeOptions& o, std::mt19937_64& rng, Layout& l) {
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
  for (const Wall& wall : walls) {
    const bool joins = find(wall.a) != find(wall.b);
    const bool extra = Uniform(rng, 0, 1) < o.extra_door_probability;
    if (!joins && !extra) continue;
    if (joins) parent[find(wall.a)] = find(wall.b);
    CutDoor(o, wall, rng, l);
  }
}

// The start: somewhere in a room, clear of the walls.
Eigen::Vector2d PickStart(const HomeOptions& o, const Layout& l, std::mt19937_64& rng) {
  const int start_room = UniformInt(rng, 0, o.rooms_x * o.rooms_y - 1);
  const Rect sr = l.Room(start_room % o.rooms_x, start_room / o.rooms_x);
  const Eigen::Vector2d start(Uniform(rng, sr.lo.x() + 0.6, sr.hi.x() - 0.6),
                              Uniform(rng, sr.lo.y() + 0.6, sr.hi.y() - 0.6));
  return start;
}

// A piece `length` x `depth` in room `r`: against a wall (long side along it) or free-standing;
// nullopt when it does not fit the way drawn.
std::optional<maps::Polygon> PlacePiece(const Rect& r, double length, double depth,
                                        std::mt19937_64& rng) {
  if (Uniform(rng, 0, 1) < 0.7) {
    const int side = UniformInt(rng, 0, 3);  // 0 south, 1 east, 2 north, 3 west
    const bool horizontal = side % 2 == 0;
    const double span = horizontal ? r.hi.x() - r.lo.x() : r.hi.y() - r.lo.y();
    if (span < length + 0.1) return std::nullopt;
    const double along = Uniform(rng, length / 2 + 0.05, span - length / 2 - 0.05);
    const double off = depth / 2 + 0.02;
    const std::array<Eigen::Vector2d, 4> centres = {
        Eigen::Vector2d{r.lo.x() + along, r.lo.y() + off},
        Eigen::Vector2d{r.hi.x() - off, r.lo.y() + along},
        Eigen::Vector2d{r.lo.x() + along, r.hi.y() - off},
        Eigen::Vector2d{r.lo.x() + off, r.lo.y() + along}};
    return RectanglePolygon(centres[side], length, depth, horizontal ? 0.0 : M_PI / 2);
  }
  const double margin = kPassage + std::max(length, depth) / 2;
  if (r.hi.x() - r.lo.x() < 2 * margin || r.hi.y() - r.lo.y() < 2 * margin) return std::nullopt;
  const Eigen::Vector2d c(Uniform(rng, r.lo.x() + margin, r.hi.x() - margin),
                          Uniform(rng, r.lo.y() + margin, r.hi.y() - margin));
  return RectanglePolygon(c, length, depth, Uniform(rng, 0, M_PI));
}

// Inside its room, away from the start and the doors, and apart from the other pieces so that
// the robot passes between them.
bool FitsAmong(const Rect& bounds, const Rect& r, const Eigen::Vector2d& start, const Layout& l,
               const std::vector<Piece>& pieces) {
  bool ok = bounds.lo.x() >= r.lo.x() && bounds.lo.y() >= r.lo.y() && bounds.hi.x() <= r.hi.x() &&
            bounds.hi.y() <= r.hi.y() && bounds.DistanceTo(start) > 0.8;
  for (const auto& d : l.doors) ok = ok && bounds.DistanceTo(d) > kDoorKeepOut;
  for (const auto& p : pieces) ok = ok && !bounds.Grown(kPassage).Overlaps(p.bounds);
  return ok;
}

// Furniture, room by room.
std::vector<Piece> Furnish(const HomeOptions& o, const Layout& l, const Eigen::Vector2d& start,
                           std::mt19937_64& rng) {
  const double res = o.resolution_m;
  std::vector<Piece> pieces;
  std::array<int, kKinds.size()> counts{};
  for (int j = 0; j < o.rooms_y; ++j) {
    for (int i = 0; i < o.rooms_x; ++i) {
      const Rect r = l.Room(i, j);
      const int n = UniformInt(rng, o.furniture_min, o.furniture_max);
      for (int k = 0, placed = 0; placed < n && k < 60 * n; ++k) {
        const size_t kind_index = rng() % kKinds.size();
        const Kind& kind = kKinds[kind_index];
        const double length = Snap(Uniform(rng, kind.length_min, kind.length_max), res);
        const double depth = Snap(Uniform(rng, kind.depth_min, kind.depth_max), res);
        auto polygon = PlacePiece(r, length, depth, rng);
        if (!polygon) continue;
        const Rect bounds = BoundsOf(*polygon);
        if (!FitsAmong(bounds, r, start, l, pieces)) continue;
        pieces.push_back({std::string(kind.name) + " " + std::to_string(++counts[kind_index]),
                          std::move(*polygon), bounds, kind.height_m});
        ++placed;
      }
    }
  }
  return pieces;
}

// Keeps only furniture the robot can look at from the start; drawing it may wall off others,
// so repeats until nothing changes. The grid with the furniture kept.
Result<maps::OccupancyGrid> KeepReachable(const HomeOptions& o, const Layout& l,
                                          const Eigen::Vector2d& start,
                                          std::vector<Piece>& pieces) {
  maps::OccupancyGrid grid;
  for (bool changed = true; changed;) {
    grid = Rasterise(l.info, l.free_rects, pieces);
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
  return grid;
}

// Each object's priors on every piece, and where it really is: on a piece drawn by its prior.
void PlaceObjects(const std::vector<std::string>& objects, const std::vector<Piece>& pieces,
                  std::mt19937_64& rng, GeneratedHome& home) {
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
    const Piece& piece = pieces[pick(rng)];
    const Eigen::Vector2d c = maps::Centroid(piece.polygon);
    const Eigen::Vector2d half = (piece.bounds.hi - piece.bounds.lo) * 0.15;
    Eigen::Vector2d xy(c.x() + Uniform(rng, -half.x(), half.x()),
                       c.y() + Uniform(rng, -half.y(), half.y()));
    if (!maps::ContainsEvenOdd(piece.polygon, xy)) xy = c;
    home.truth.push_back({object, piece.name, xy});
  }
}

// The map as map_server files, decoded by the importer clients use.
Status WriteMap(const maps::OccupancyGrid& grid, const std::string& name, double res,
                GeneratedHome& home) {
  home.image = Pgm(grid, name);
  char yaml[256];
  std::snprintf(yaml, sizeof yaml,
                "image: %s.pgm\nresolution: %.3f\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
                name.c_str(), res);
  home.yaml_text = yaml;
  SEEKD_ASSIGN_OR_RETURN(home.yaml, maps::ParseMapYaml(home.yaml_text));
  SEEKD_ASSIGN_OR_RETURN(home.grid, maps::DecodeMapImage(home.yaml, home.image));
  for (const auto& spec : home.locations) {
    SEEKD_RETURN_IF_ERROR(maps::ValidateLocationSpec(spec, &home.grid.info()));
  }
  return Status::Ok();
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
  SEEKD_RETURN_IF_ERROR(CheckOptions(o));
  std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
  Layout layout = PlanRooms(o, rng);
  CutDoors(o, rng, layout);
  const Eigen::Vector2d start = PickStart(o, layout, rng);
  std::vector<Piece> pieces = Furnish(o, layout, start, rng);
  SEEKD_ASSIGN_OR_RETURN(const maps::OccupancyGrid grid, KeepReachable(o, layout, start, pieces));

  GeneratedHome home;
  home.name = name;
  home.start = {start.x(), start.y(), Uniform(rng, -M_PI, M_PI)};
  std::vector<std::string> objects(kObjects.begin(), kObjects.begin() + o.objects);
  for (const auto& p : pieces) {
    maps::LocationSpec spec;
    spec.name = p.name;
    spec.polygon = p.polygon;
    spec.height_m = p.height_m;
    home.locations.push_back(std::move(spec));
  }
  PlaceObjects(objects, pieces, rng, home);
  std::vector<std::string> shuffled = objects;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  shuffled.resize(UniformInt(rng, o.targets_min, o.targets_max));
  home.targets = std::move(shuffled);
  SEEKD_RETURN_IF_ERROR(WriteMap(grid, name, o.resolution_m, home));
  return home;
}

}  // namespace seekd::experiments
