#include "engine/robot/heading_masks.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "engine/global/planning_map.hpp"
#include "engine/grid/grid_directions.hpp"
#include "engine/grid/map_file.hpp"
#include "engine/robot/footprint_checker.hpp"
#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

TEST(HeadingMasks, APointRobotKeepsEveryFreeCell) {
  const auto m = test::parse_ascii_map({"..#..", ".?...", "....."});
  const auto masks = heading_masks(m.grid, DistanceField(m.grid), Footprint::circle(0.0), 0.0);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      EXPECT_EQ(masks.at({x, y}), m.grid.is_free({x, y}) ? kAllHeadings : 0);
    }
  }
}

TEST(HeadingMasks, ADiscKeepsTheCellsWhereItFits) {
  const auto m = test::parse_ascii_map({"#########", ".........", ".........", ".........", ".........", ".........",
                                        "#########"});
  const auto masks = heading_masks(m.grid, DistanceField(m.grid), Footprint::circle(1.2), 0.0);
  // Only the rows 1.5 and 2.5 m from a wall have room for 1.2 m.
  EXPECT_EQ(masks.at({4, 1}), 0);
  EXPECT_EQ(masks.at({4, 2}), kAllHeadings);
  EXPECT_EQ(masks.at({4, 3}), kAllHeadings);
  EXPECT_EQ(masks.at({4, 4}), kAllHeadings);
  EXPECT_EQ(masks.at({4, 5}), 0);
}

TEST(HeadingMasks, ARectangleInANarrowCorridorMayOnlyFaceAlongIt) {
  // A corridor 1.0 m wide (10 cells of 0.1 m) running along x.
  std::vector<std::string> rows(14, std::string(40, '.'));
  rows[0] = rows[1] = rows[12] = rows[13] = std::string(40, '#');
  const auto m = test::parse_ascii_map(rows, 0.1);
  const DistanceField df(m.grid);
  const auto masks = heading_masks(m.grid, df, Footprint::rectangle(1.0, 0.6), 0.05);
  const std::uint8_t along = (1u << 0) | (1u << 1);
  EXPECT_EQ(masks.at({20, 6}), along);  // the corridor's middle rows
  EXPECT_EQ(masks.at({20, 7}), along);
  EXPECT_EQ(masks.at({20, 3}), 0);      // too near a wall for any heading
}

class HeadingMasksOnBundledMap : public ::testing::TestWithParam<std::string> {};

TEST_P(HeadingMasksOnBundledMap, AreTheClearanceRuleAtCellCentres) {
  const PlanningMap map(read_map_file(std::string(DRIFT_MAPS_DIR) + "/" + GetParam() + ".yaml"), {});
  const OccupancyGrid& g = map.grid();
  std::mt19937_64 rng(7);
  int partial = 0;
  for (int i = 0; i < 20000; ++i) {
    const Cell c{static_cast<int>(rng() % g.width()), static_cast<int>(rng() % g.height())};
    if (!g.is_free(c)) continue;
    const std::uint8_t mask = map.headings().at(c);
    partial += mask != 0 && mask != kAllHeadings;
    const Point2 at = g.centre_of(c);
    for (int d = 0; d < 8; ++d) {
      ASSERT_EQ(((mask >> d) & 1u) != 0, map.checker().fits({at.x, at.y, kGridHeading[d]}, map.params().margin))
          << "cell " << c.x << ", " << c.y << " heading " << d;
    }
    EXPECT_EQ(map.traversable().is_free(c), mask != 0);
  }
  EXPECT_GT(partial, 10);
}

INSTANTIATE_TEST_SUITE_P(Maps, HeadingMasksOnBundledMap, ::testing::Values("demo", "mine_b"));

}  // namespace
}  // namespace drift
