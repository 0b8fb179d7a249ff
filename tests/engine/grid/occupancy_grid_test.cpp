#include "engine/grid/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

TEST(OccupancyGrid, WorldToCellAndBack) {
  const OccupancyGrid g(10, 5, 0.5, {2.0, -1.0});
  EXPECT_EQ(g.cell_at({2.0, -1.0}), (Cell{0, 0}));
  EXPECT_EQ(g.cell_at({2.49, -0.51}), (Cell{0, 0}));
  EXPECT_EQ(g.cell_at({2.5, -0.5}), (Cell{1, 1}));
  EXPECT_EQ(g.cell_at({6.99, 1.49}), (Cell{9, 4}));
  const Point2 c = g.centre_of({3, 2});
  EXPECT_DOUBLE_EQ(c.x, 2.0 + 3.5 * 0.5);
  EXPECT_DOUBLE_EQ(c.y, -1.0 + 2.5 * 0.5);
  EXPECT_EQ(g.cell_at(c), (Cell{3, 2}));
  // Off the grid: no cell; the saturating conversion still gives its coordinates.
  EXPECT_FALSE(g.cell_at({1.99, 0.0}).has_value());
  EXPECT_FALSE(g.cell_at({7.0, 0.0}).has_value());
  EXPECT_EQ(g.cell_towards({1.99, 0.0}), (Cell{-1, 2}));
  EXPECT_EQ(g.cell_towards({7.0, 1.5}), (Cell{10, 5}));
}

TEST(OccupancyGrid, CellsWithinABoxAreClippedToTheGrid) {
  const OccupancyGrid g(10, 5, 0.5, {2.0, -1.0});
  const auto [x0, y0, x1, y1] = g.cells_within({2.6, -0.4}, {3.4, 0.1});
  EXPECT_EQ(x0, 1); EXPECT_EQ(y0, 1); EXPECT_EQ(x1, 2); EXPECT_EQ(y1, 2);
  const auto all = g.cells_within({-100, -100}, {100, 100});
  EXPECT_EQ(all.x0, 0); EXPECT_EQ(all.y0, 0); EXPECT_EQ(all.x1, 9); EXPECT_EQ(all.y1, 4);
  const auto none = g.cells_within({50, 50}, {60, 60});
  EXPECT_GT(none.x0, none.x1);
}

// A point a million metres off a 0.1 mm grid is 1e10 cells away: past int, so the
// conversion saturates (UBSan would flag an overflowing one), and NaN is outside too.
TEST(OccupancyGrid, AFarPointOrNaNIsACellOutsideTheGrid) {
  const OccupancyGrid g(10, 10, 1e-4);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Point2 p : {Point2{1e6, 0}, Point2{-1e6, 0}, Point2{0, 1e6}, Point2{0, -1e6}, Point2{nan, 0}, Point2{0, nan},
                         Point2{inf, 0}, Point2{-inf, 0}}) {
    EXPECT_FALSE(g.cell_at(p).has_value()) << p.x << ", " << p.y;
    EXPECT_FALSE(g.contains(g.cell_towards(p))) << p.x << ", " << p.y;
  }
  EXPECT_EQ(g.cell_towards({1e6, -1e6}).x, 1000000000);
  EXPECT_EQ(g.cell_towards({1e6, -1e6}).y, -1000000000);
  EXPECT_EQ(g.cell_at({5.5e-4, 2.5e-4}), (Cell{5, 2}));
}

TEST(OccupancyGrid, ContainsPointExcludesFarEdgesAndNaN) {
  const OccupancyGrid g(4, 4, 1.0);
  EXPECT_TRUE(g.contains_point({0.0, 0.0}));
  EXPECT_TRUE(g.contains_point({3.999, 3.999}));
  EXPECT_FALSE(g.contains_point({4.0, 1.0}));
  EXPECT_FALSE(g.contains_point({-0.001, 1.0}));
  EXPECT_FALSE(g.contains_point({std::nan(""), 1.0}));
  EXPECT_FALSE(g.contains_point({std::numeric_limits<double>::infinity(), 1.0}));
}

TEST(OccupancyGrid, OneByOneMap) {
  OccupancyGrid g(1, 1, 0.1);
  EXPECT_EQ(g.cell_count(), 1);
  EXPECT_TRUE(g.is_free({0, 0}));
  EXPECT_FALSE(g.is_free({1, 0}));
  g.set({0, 0}, CellState::Unknown);
  EXPECT_EQ(g.count(CellState::Unknown), 1);
}

TEST(OccupancyGrid, CountsEachStateInOnePassAsCountDoes) {
  OccupancyGrid g(5, 4, 0.5);  // 20 cells, free
  for (int x = 0; x < 5; ++x) g.set({x, 0}, CellState::Occupied);
  g.set({1, 2}, CellState::Unknown);
  g.set({3, 3}, CellState::Unknown);
  const OccupancyGrid::StateCounts n = g.counts();
  EXPECT_EQ(n.free, 13);
  EXPECT_EQ(n.occupied, 5);
  EXPECT_EQ(n.unknown, 2);
  EXPECT_EQ(n.free, g.count(CellState::Free));
  EXPECT_EQ(n.occupied, g.count(CellState::Occupied));
  EXPECT_EQ(n.unknown, g.count(CellState::Unknown));
}

TEST(OccupancyGrid, RejectsBadSizesAndResolutions) {
  EXPECT_THROW(OccupancyGrid(0, 5, 1.0), EngineError);
  EXPECT_THROW(OccupancyGrid(5, -1, 1.0), EngineError);
  EXPECT_THROW(OccupancyGrid(5, 5, 0.0), EngineError);
  EXPECT_THROW(OccupancyGrid(5, 5, -0.1), EngineError);
  EXPECT_THROW(OccupancyGrid(5, 5, std::nan("")), EngineError);
  EXPECT_THROW(OccupancyGrid(5, 5, 1.0, {std::nan(""), 0.0}), EngineError);
}

TEST(OccupancyGrid, RejectsMoreCellsThanTheLimit) {
  try {
    OccupancyGrid(1000, 1000, 1.0, {}, CellState::Free, 999'999);
    FAIL() << "expected TooLarge";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::TooLarge);
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos);
  }
}

}  // namespace
}  // namespace drift
