// Exact self-intersection test for a polygon's boundary: a Shamos-Hoey sweep, O(n log n), on
// coordinates snapped to whole nanometres so that every orientation is computed exactly in
// 128-bit integers (no tolerance, so a dense but simple polygon is never refused).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include "seekd/maps/polygon.hpp"

namespace seekd::maps {
namespace {

struct Point {
  std::int64_t x, y;
  friend bool operator==(const Point&, const Point&) = default;
  friend bool operator<(const Point& a, const Point& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  }
};

__extension__ using Wide = __int128;  // exact products of 48-bit differences

constexpr double kUnitsPerMetre = 1e9;

Point Snap(const Eigen::Vector2d& v) {
  return {std::llround(v.x() * kUnitsPerMetre), std::llround(v.y() * kUnitsPerMetre)};
}

// +1 when b is left of o->a, -1 right, 0 on the line. Exact: |coordinates| < 2^47.
int Orient(const Point& o, const Point& a, const Point& b) {
  const Wide c =
      static_cast<Wide>(a.x - o.x) * (b.y - o.y) - static_cast<Wide>(a.y - o.y) * (b.x - o.x);
  return (c > 0) - (c < 0);
}

bool InBox(const Point& a, const Point& b, const Point& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

bool Touch(const Point& a, const Point& b, const Point& c, const Point& d) {
  const int o1 = Orient(a, b, c), o2 = Orient(a, b, d);
  const int o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && InBox(a, b, c)) || (o2 == 0 && InBox(a, b, d)) ||
         (o3 == 0 && InBox(c, d, a)) || (o4 == 0 && InBox(c, d, b));
}

// An edge from its lexicographically smaller endpoint `l` to the larger `r`.
struct Segment {
  Point l, r;
  std::size_t edge;
};

// Is s below t? Valid for two segments that are both crossed by the sweep line and do not
// meet: compared where the later of them starts. Ties (only possible when they meet, which
// the sweep reports) are broken by edge index so the order stays strict.
bool Below(const Segment& s, const Segment& t) {
  if (s.edge == t.edge) return false;
  if (t.l < s.l) return !Below(t, s);
  const int at_start = Orient(s.l, s.r, t.l);
  if (s.l != t.l && at_start != 0) return at_start > 0;
  const int at_end = Orient(s.l, s.r, t.r);
  if (at_end != 0) return at_end > 0;
  return s.edge < t.edge;
}

struct ByHeight {
  bool operator()(const Segment& s, const Segment& t) const { return Below(s, t); }
};

class Sweep {
 public:
  explicit Sweep(const std::vector<Point>& v) : v_(v), n_(v.size()), slots_(v.size()) {}

  std::optional<EdgeContact> Run() {
    struct Event {
      Point at;
      bool insert;
      std::size_t edge;
    };
    std::vector<Event> events;
    events.reserve(2 * n_);
    for (std::size_t i = 0; i < n_; ++i) {
      const Segment s = SegmentOf(i);
      events.push_back({s.l, true, i});
      events.push_back({s.r, false, i});
    }
    // At one point, edges that end there leave before edges that start there arrive: two edges
    // meeting only at a shared vertex are then never side by side.
    std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
      if (a.at != b.at) return a.at < b.at;
      return a.insert < b.insert;
    });
    for (const Event& e : events) {
      const auto found = e.insert ? Insert(e.edge) : Remove(e.edge);
      if (found) return found;
    }
    return std::nullopt;
  }

 private:
  using Status = std::set<Segment, ByHeight>;

  Segment SegmentOf(std::size_t i) const {
    const Point& a = v_[i];
    const Point& b = v_[(i + 1) % n_];
    return a < b ? Segment{a, b, i} : Segment{b, a, i};
  }

  bool Neighbours(std::size_t i, std::size_t j) const {
    return (i + 1) % n_ == j || (j + 1) % n_ == i;
  }

  // Neighbours share a vertex by construction; their overlap is checked before the sweep.
  std::optional<EdgeContact> Check(const Segment& s, const Segment& t) const {
    if (Neighbours(s.edge, t.edge) || !Touch(s.l, s.r, t.l, t.r)) return std::nullopt;
    return EdgeContact{std::min(s.edge, t.edge), std::max(s.edge, t.edge)};
  }

  std::optional<EdgeContact> Insert(std::size_t edge) {
    const auto it = status_.insert(SegmentOf(edge)).first;
    slots_[edge] = it;
    if (it != status_.begin()) {
      if (auto c = Check(*std::prev(it), *it)) return c;
    }
    if (std::next(it) != status_.end()) return Check(*it, *std::next(it));
    return std::nullopt;
  }

  std::optional<EdgeContact> Remove(std::size_t edge) {
    const auto it = slots_[edge];
    const auto next = status_.erase(it);
    if (next == status_.begin() || next == status_.end()) return std::nullopt;
    return Check(*std::prev(next), *next);
  }

  const std::vector<Point>& v_;
  std::size_t n_;
  Status status_;
  std::vector<Status::iterator> slots_;
};

}  // namespace

std::optional<EdgeContact> FindSelfContact(const Polygon& polygon) {
  const std::size_t n = polygon.size();
  std::vector<Point> v(n);
  std::transform(polygon.begin(), polygon.end(), v.begin(), Snap);
  // A vertex visited twice: its two pairs of edges meet there.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return v[a] < v[b] || (v[a] == v[b] && a < b); });
  for (std::size_t k = 1; k < n; ++k) {
    if (v[order[k]] == v[order[k - 1]]) return EdgeContact{order[k - 1], order[k], true};
  }
  // Neighbouring edges that fold back onto each other overlap along a stretch.
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = v[i];
    const Point& shared = v[(i + 1) % n];
    const Point& q = v[(i + 2) % n];
    const bool same_way = static_cast<Wide>(p.x - shared.x) * (q.x - shared.x) +
                              static_cast<Wide>(p.y - shared.y) * (q.y - shared.y) >
                          0;
    if (Orient(shared, p, q) == 0 && same_way) {
      return EdgeContact{i, (i + 1) % n};
    }
  }
  return Sweep(v).Run();
}

bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  return Touch(Snap(a), Snap(b), Snap(c), Snap(d));
}

bool AllCollinear(const Polygon& polygon) {
  const Point a = Snap(polygon[0]), b = Snap(polygon[1]);
  for (std::size_t i = 2; i < polygon.size(); ++i) {
    if (Orient(a, b, Snap(polygon[i])) != 0) return false;
  }
  return true;
}

}  // namespace seekd::maps
