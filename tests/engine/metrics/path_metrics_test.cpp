#include "engine/metrics/path_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

TEST(PathMetrics, EmptyPathIsAllZeros) {
  const OccupancyGrid g(3, 3, 1.0);
  const PathMetrics m = measure_path({}, g, DistanceField(g), RoadwayWidth(g));
  EXPECT_EQ(m.length_m, 0.0);
  EXPECT_EQ(m.inflection_points, 0);
}

TEST(PathMetrics, CountsInflectionsAndCornerCrossings) {
  const auto a = test::parse_ascii_map({
      ".....",
      ".#...",
      ".....",
  }, 0.5);
  // (0,0) -> (1,0) -> (2,1) cuts past the block at (1,1); then (3,1) -> (4,2) does not.
  const std::vector<Cell> path{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}};
  const PathMetrics m = measure_path(path, a.grid, DistanceField(a.grid), RoadwayWidth(a.grid));
  EXPECT_EQ(m.corner_crossings, 1);
  EXPECT_EQ(m.inflection_points, 3);
  EXPECT_DOUBLE_EQ(m.length_m, 0.5 * (2.0 + 2.0 * std::sqrt(2.0)));
  EXPECT_DOUBLE_EQ(m.min_clearance_m, 0.5);
}

TEST(PathMetrics, CentreOffsetOfAPathAlongTheWall) {
  const auto a = test::parse_ascii_map({
      "##########",
      "..........",
      "..........",
      "..........",
      "##########",
  }, 1.0);
  // Away from the map's left and right edges, which count as walls too.
  const std::vector<Cell> wall_side{{3, 1}, {4, 1}, {5, 1}, {6, 1}};
  const std::vector<Cell> centre{{3, 2}, {4, 2}, {5, 2}, {6, 2}};
  const DistanceField d(a.grid);
  const RoadwayWidth w(a.grid);
  EXPECT_DOUBLE_EQ(measure_path(wall_side, a.grid, d, w).mean_centre_offset_m, 1.0);
  EXPECT_DOUBLE_EQ(measure_path(centre, a.grid, d, w).mean_centre_offset_m, 0.0);
  EXPECT_DOUBLE_EQ(measure_path(centre, a.grid, d, w).mean_clearance_m, 2.0);
}

TEST(PathMetrics, PolylineMeasuresMatchTheCellPathOfTheSameRoute) {
  const auto a = test::parse_ascii_map({
      "##########",
      "..........",
      "..........",
      "..........",
      "##########",
  }, 1.0);
  const DistanceField d(a.grid);
  const RoadwayWidth w(a.grid);
  const std::vector<Cell> cells{{3, 1}, {4, 1}, {5, 1}, {6, 1}};
  std::vector<Point2> metres;
  for (const Cell c : cells) metres.push_back(a.grid.centre_of(c));
  const PathMetrics by_cell = measure_path(cells, a.grid, d, w);
  const PathMetrics by_point = measure_polyline(metres, a.grid, d, w);
  EXPECT_DOUBLE_EQ(by_point.length_m, by_cell.length_m);
  EXPECT_DOUBLE_EQ(by_point.mean_centre_offset_m, by_cell.mean_centre_offset_m);
  EXPECT_DOUBLE_EQ(by_point.min_clearance_m, by_cell.min_clearance_m);
  // A curve that leaves the wall for the centre line: the offset falls from 1 to 0.
  const std::vector<Point2> curve{{3.5, 1.5}, {5.5, 2.5}, {7.5, 2.5}};
  const PathMetrics c = measure_polyline(curve, a.grid, d, w);
  EXPECT_GT(c.mean_centre_offset_m, 0.0);
  EXPECT_LT(c.mean_centre_offset_m, 1.0);
  EXPECT_DOUBLE_EQ(c.max_centre_offset_m, 1.0);
  EXPECT_EQ(c.inflection_points, 0);
}

}  // namespace
}  // namespace drift
