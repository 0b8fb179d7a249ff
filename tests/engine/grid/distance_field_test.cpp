#include "engine/grid/distance_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

TEST(DistanceField, MapEdgeCountsAsObstacle) {
  const OccupancyGrid g(1, 1, 0.5);
  const DistanceField d(g);
  EXPECT_FLOAT_EQ(d.at({0, 0}), 0.5f);
}

TEST(DistanceField, EuclideanDistanceToNearestNonFreeCellCentre) {
  const auto m = test::parse_ascii_map({
      "...........",
      "...........",
      "...........",
      ".....#.....",
      "...........",
      "...........",
      "...........",
  }, 0.1);
  const DistanceField d(m.grid);
  // The obstacle is at (5, 3); the map edge is 4 cells from it on every side.
  EXPECT_FLOAT_EQ(d.at({5, 3}), 0.0f);
  EXPECT_NEAR(d.at({6, 3}), 0.1, 1e-6);
  EXPECT_NEAR(d.at({6, 4}), 0.1 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(d.at({7, 4}), 0.1 * std::sqrt(5.0), 1e-6);
  EXPECT_NEAR(d.at({5, 6}), 0.1, 1e-6);  // the top edge is nearer than the obstacle
}

TEST(DistanceField, UnknownCellsAreNotFree) {
  const auto m = test::parse_ascii_map({"...?..."});
  const DistanceField d(m.grid);
  EXPECT_FLOAT_EQ(d.at({3, 0}), 0.0f);
  EXPECT_FLOAT_EQ(d.at({2, 0}), 1.0f);
}

TEST(DistanceField, AllObstacleMapIsZero) {
  const OccupancyGrid g(4, 3, 1.0, {}, CellState::Occupied);
  const DistanceField d(g);
  for (float v : d.values()) EXPECT_EQ(v, 0.0f);
}

TEST(DistanceField, PointClearanceIsConservative) {
  const auto m = test::parse_ascii_map({
      ".........",
      ".........",
      ".........",
      ".........",
      "#........",
  }, 1.0);
  const DistanceField d(m.grid);
  const float c = d.point_clearance(m.grid, {4.9, 2.9});
  // The exact distance from (4.9, 2.9) to anything blocked: the map's top edge at y = 5
  // (the obstacle square [0,1]x[0,1] is 4.34 m away, the other edges farther than 2.1 m).
  const double exact = 5.0 - 2.9;
  EXPECT_LE(c, exact);
  EXPECT_GT(c, 0.0f);
  EXPECT_EQ(d.point_clearance(m.grid, {-1.0, 0.0}), 0.0f);
}

}  // namespace
}  // namespace drift
