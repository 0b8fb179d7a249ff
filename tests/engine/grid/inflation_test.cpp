#include "engine/grid/inflation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/grid/footprint.hpp"
#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

TEST(Inflation, ZeroRadiusKeepsEveryFreeCell) {
  const auto m = test::parse_ascii_map({"..#..", ".?...", "....."});
  const OccupancyGrid out = inflate(m.grid, DistanceField(m.grid), 0.0);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      EXPECT_EQ(out.is_free({x, y}), m.grid.is_free({x, y}));
    }
  }
}

TEST(Inflation, RadiusClosesCellsNearObstaclesAndUnknown) {
  const auto m = test::parse_ascii_map({
      "#########",
      ".........",
      ".........",
      ".........",
      ".........",
      ".........",
      "#########",
  }, 1.0);
  // Radius 1.2 needs clearance >= 1.2 + 0.707 cells: only rows 2..4 (clearance 2, 3, 2) remain.
  const OccupancyGrid out = inflate(m.grid, DistanceField(m.grid), 1.2);
  EXPECT_FALSE(out.is_free({4, 1}));
  EXPECT_TRUE(out.is_free({4, 2}));
  EXPECT_TRUE(out.is_free({4, 3}));
  EXPECT_TRUE(out.is_free({4, 4}));
  EXPECT_FALSE(out.is_free({4, 5}));
  EXPECT_EQ(out.count(CellState::Unknown), 0);
}

TEST(Inflation, ACellKeptFreeHasItsWholeDiscClear) {
  // The obstacle is at (4, 3); its square's nearest corner is sqrt 2 - 0.707 = 0.707 m from
  // the centre of the diagonal neighbour (3, 2), its nearest side 0.5 m from (3, 3)'s.
  const auto m = test::parse_ascii_map({
      "........",
      "........",
      "........",
      "........",
      "....#...",
      "........",
      "........",
      "........",
  }, 1.0);
  const DistanceField d(m.grid);
  EXPECT_FALSE(inflate(m.grid, d, 0.70).is_free({3, 3}));
  EXPECT_TRUE(inflate(m.grid, d, 0.70).is_free({3, 2}));
  EXPECT_TRUE(disc_is_free(m.grid, d, m.grid.centre_of({3, 2}), 0.70));
  EXPECT_FALSE(inflate(m.grid, d, 0.72).is_free({3, 2}));
  EXPECT_FALSE(disc_is_free(m.grid, d, m.grid.centre_of({3, 2}), 0.72));
}

TEST(Inflation, RejectsNegativeOrNaNRadius) {
  const OccupancyGrid g(3, 3, 1.0);
  const DistanceField d(g);
  EXPECT_THROW(inflate(g, d, -0.1), EngineError);
  EXPECT_THROW(inflate(g, d, std::nan("")), EngineError);
}

}  // namespace
}  // namespace drift
