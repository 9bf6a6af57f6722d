#include "seekd/maps/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(PolygonTest, SegmentsIntersectHandlesCollinearOverlap) {
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 1}, {0, 1}, {0.4, 0.6}));
}

}  // namespace
}  // namespace seekd::maps
