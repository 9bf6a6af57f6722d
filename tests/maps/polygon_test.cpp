#include "seekd/maps/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace seekd::maps {
namespace {

Polygon Square() { return {{0, 0}, {2, 0}, {2, 2}, {0, 2}}; }

// An L shape: the 2 x 2 square minus its top-right 1 x 1 quarter. Area 3.
Polygon LShape() { return {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}; }

GridInfo TenByTen() {
  GridInfo g;
  g.resolution = 0.1;
  g.width = 100;
  g.height = 100;
  return g;  // covers [0, 10] x [0, 10] m
}

TEST(PolygonTest, NormalisedDropsClosingAndRepeatedVertices) {
  const Polygon p = Normalised({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 0}});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[2], Eigen::Vector2d(1, 1));
}

TEST(PolygonTest, ValidatesAGoodPolygon) {
  EXPECT_TRUE(ValidatePolygon(Square()).ok());
  EXPECT_TRUE(ValidatePolygon(LShape()).ok());
  const GridInfo grid = TenByTen();
  EXPECT_TRUE(ValidatePolygon(Square(), &grid).ok());
}

TEST(PolygonTest, RejectsFewerThanThreeVertices) {
  const Status s = ValidatePolygon(Normalised({{0, 0}, {1, 1}, {1, 1}, {0, 0}}));
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("at least 3"), std::string::npos);
}

TEST(PolygonTest, RejectsNonFiniteCoordinates) {
  const Status s = ValidatePolygon({{0, 0}, {NAN, 0}, {1, 1}});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("non-finite"), std::string::npos);
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {INFINITY, 0}, {1, 1}}).ok());
}

TEST(PolygonTest, RejectsZeroArea) {
  const Status s = ValidatePolygon({{0, 0}, {1, 0}, {2, 0}});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("zero area"), std::string::npos);
}

TEST(PolygonTest, RejectsSelfIntersectingBowTie) {
  const Status s = ValidatePolygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("self-intersecting"), std::string::npos) << s.message();
}

TEST(PolygonTest, RejectsAVertexTouchingAnotherEdge) {
  // The vertex (1, 0) of the spike lies on the bottom edge.
  const Status s = ValidatePolygon({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
}

TEST(PolygonTest, RejectsPolygonOutsideTheMap) {
  const GridInfo grid = TenByTen();
  const Status s = ValidatePolygon({{9, 9}, {11, 9}, {11, 11}, {9, 11}}, &grid);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("outside the map"), std::string::npos);
}

TEST(PolygonTest, SignedAreaByShoelace) {
  EXPECT_DOUBLE_EQ(SignedArea(Square()), 4.0);
  EXPECT_DOUBLE_EQ(SignedArea(LShape()), 3.0);
  Polygon cw = Square();
  std::reverse(cw.begin(), cw.end());
  EXPECT_DOUBLE_EQ(SignedArea(cw), -4.0);
}

TEST(PolygonTest, ExactCentroidOfSquareAndLShape) {
  const Eigen::Vector2d c = Centroid(Square());
  EXPECT_NEAR(c.x(), 1.0, 1e-12);
  EXPECT_NEAR(c.y(), 1.0, 1e-12);
  // L = bottom 2x1 rectangle (area 2, centre (1, 0.5)) + top-left 1x1 square (area 1, centre
  // (0.5, 1.5)): centroid = ((2*1 + 1*0.5)/3, (2*0.5 + 1*1.5)/3) = (5/6, 5/6).
  const Eigen::Vector2d l = Centroid(LShape());
  EXPECT_NEAR(l.x(), 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(l.y(), 5.0 / 6.0, 1e-12);
}

TEST(PolygonTest, MonteCarloCentroidAgreesWithExactWithinTolerance) {
  // With 20000 samples the standard error per axis is about sigma/sqrt(n_inside) < 0.6/120 =
  // 0.005 m; 0.03 m is six standard errors.
  std::mt19937_64 rng(42);
  for (const Polygon& p : {Square(), LShape(), Polygon{{0, 0}, {4, 0}, {0, 3}}}) {
    const Eigen::Vector2d exact = Centroid(p);
    const Eigen::Vector2d mc = MonteCarloCentroid(p, 20000, rng);
    EXPECT_LT((exact - mc).norm(), 0.03) << exact.transpose() << " vs " << mc.transpose();
  }
}

TEST(PolygonTest, EvenOddContainment) {
  EXPECT_TRUE(ContainsEvenOdd(LShape(), {0.5, 0.5}));
  EXPECT_TRUE(ContainsEvenOdd(LShape(), {0.5, 1.5}));
  EXPECT_FALSE(ContainsEvenOdd(LShape(), {1.5, 1.5}));  // the missing quarter
  EXPECT_FALSE(ContainsEvenOdd(LShape(), {3, 0.5}));
}

TEST(PolygonTest, PointSegmentDistanceClampsTheProjection) {
  const Eigen::Vector2d v(0, 0), w(4, 0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({2, 3}, v, w), 3.0);             // t = 0.5: perpendicular
  EXPECT_DOUBLE_EQ(PointSegmentDistance({-3, 4}, v, w), 5.0);            // t < 0: to v, 3-4-5
  EXPECT_DOUBLE_EQ(PointSegmentDistance({7, 4}, v, w), 5.0);             // t > 1: to w
  EXPECT_DOUBLE_EQ(PointSegmentDistance({1, 1}, v, v), std::sqrt(2.0));  // degenerate
}

TEST(PolygonTest, PointPolygonDistanceIsTheMinimumOverAllEdges) {
  // Point (1, 2.5) above the square: the nearest edge is the top one (0.5 m away), the third
  // edge. The paper's algorithm 2.1 returns after the first edge, (0,0)-(2,0): 2.5 m.
  const Eigen::Vector2d p(1, 2.5);
  EXPECT_DOUBLE_EQ(PointPolygonDistance(Square(), p), 0.5);
  EXPECT_DOUBLE_EQ(PointSegmentDistance(p, Square()[0], Square()[1]), 2.5);
  // Inside the L's notch, (1.5, 1.5) is 0.5 m from both inner edges.
  EXPECT_DOUBLE_EQ(PointPolygonDistance(LShape(), {1.5, 1.5}), 0.5);
}

Polygon Circle(int vertices, double radius) {
  Polygon p;
  for (int i = 0; i < vertices; ++i) {
    const double a = 2 * M_PI * i / vertices;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return p;
}

TEST(PolygonTest, AcceptsADenseCircle) {
  // Neighbouring edges of a 10,000-vertex circle turn by 0.036 degrees: a tolerance-based
  // orientation calls many of them collinear.
  EXPECT_TRUE(ValidatePolygon(Circle(static_cast<int>(kMaxPolygonVertices), 1.0)).ok());
  EXPECT_FALSE(FindSelfContact(Circle(100'000, 1.0)).has_value());
  EXPECT_FALSE(FindSelfContact(Circle(100'000, 0.05)).has_value());
}

TEST(PolygonTest, RefusesMoreVerticesThanTheLimitByName) {
  const Status s = ValidatePolygon(Circle(static_cast<int>(kMaxPolygonVertices) + 1, 1.0));
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("at most 10000"), std::string::npos) << s.message();
}

TEST(PolygonTest, RefusesCoordinatesFarFromTheOrigin) {
  const Status s = ValidatePolygon({{0, 0}, {1e300, 0}, {1, 1}});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("100 km"), std::string::npos) << s.message();
}

TEST(PolygonTest, RefusesAVertexVisitedTwice) {
  // A figure of eight through (1, 1): two triangles sharing one vertex.
  const Status s = ValidatePolygon({{0, 0}, {1, 1}, {2, 0}, {2, 2}, {1, 1}, {0, 2}});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("same point"), std::string::npos) << s.message();
}

TEST(PolygonTest, RefusesNeighboursThatFoldBack) {
  const Status s = ValidatePolygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("overlap"), std::string::npos) << s.message();
}

// The O(n^2) definition: a pair of non-neighbouring edges meets, or neighbours overlap.
bool BruteForceSelfContact(const Polygon& p) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector2d &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
      const bool next = j == i + 1, prev = i == 0 && j == n - 1;
      if (!next && !prev) {
        if (SegmentsIntersect(a, b, c, d)) return true;
        continue;
      }
      // Neighbours meet at their shared vertex; anything more is an overlap.
      const Eigen::Vector2d& shared = next ? b : a;
      const Eigen::Vector2d& u = next ? a : b;
      const Eigen::Vector2d& w = next ? d : c;
      const double cross =
          (u - shared).x() * (w - shared).y() - (u - shared).y() * (w - shared).x();
      if (cross == 0 && (u - shared).dot(w - shared) > 0) return true;
    }
  }
  return false;
}

TEST(PolygonTest, SweepAgreesWithTheBruteForceDefinition) {
  // Small integer coordinates: many collinear, touching and vertical edges, all exact in double.
  std::mt19937_64 rng(7);
  int simple = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 8);
    const int span = 2 + static_cast<int>(rng() % 5);
    std::uniform_int_distribution<int> coordinate(0, span);
    Polygon p;
    for (int i = 0; i < n; ++i) p.emplace_back(coordinate(rng), coordinate(rng));
    p = Normalised(std::move(p));
    if (p.size() < 3) continue;
    const bool expected = BruteForceSelfContact(p);
    simple += expected ? 0 : 1;
    ASSERT_EQ(FindSelfContact(p).has_value(), expected) << ::testing::PrintToString(p);
  }
  EXPECT_GT(simple, 1000);  // both answers are exercised
}

TEST(PolygonTest, SegmentsIntersectHandlesCollinearOverlap) {
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 1}, {0, 1}, {0.4, 0.6}));
}

}  // namespace
}  // namespace seekd::maps
