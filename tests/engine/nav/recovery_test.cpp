#include "engine/nav/recovery.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "engine/grid/distance_field.hpp"

namespace drift {
namespace {

// A roadway along x, 30 m long and `width` wide, in rock, at 0.1 m.
struct OneRoadway {
  explicit OneRoadway(double width) : grid(300, 100, 0.1, {}, CellState::Occupied) {
    for (int y = static_cast<int>(std::lround((5.0 - 0.5 * width) / 0.1)); y < std::lround((5.0 + 0.5 * width) / 0.1); ++y) {
      for (int x = 10; x < 290; ++x) grid.set({x, y}, CellState::Free);
    }
    clearance = DistanceField(grid);
    checker.emplace(grid, clearance, RobotParams{}.footprint);
  }
  OccupancyGrid grid;
  DistanceField clearance;
  std::optional<FootprintChecker> checker;
};

// The route still ahead: east along the roadway's middle from x = 15 m.
std::vector<Point2> east_from_15() {
  std::vector<Point2> route;
  for (double x = 15.0; x <= 28.0; x += 0.1) route.push_back({x, 5.0});
  return route;
}

// Backing along a route it faces away from, for 2 m at -0.3 m/s (67 periods), where it has
// room to turn: the robot turns round instead of driving the rest backwards.
TEST(Recovery, ARobotBackingAlongItsRouteTurnsRoundWhereItHasRoom) {
  const OneRoadway wide(4.0);
  const RobotParams r;
  const std::vector<Point2> route = east_from_15();
  Recovery rec;
  const RobotState backing{{15, 5, std::numbers::pi}, -0.3, 0.0};
  int periods = 0;
  while (!rec.active() && periods < 200) {
    rec.watch(*wide.checker, r, backing, route);
    ++periods;
  }
  EXPECT_EQ(rec.kind(), StartManoeuvre::TurnOnSpot);
  EXPECT_NEAR(periods * 0.3 * r.dt, 2.0, 0.05);
  RecoveryCommand cmd;
  ASSERT_TRUE(rec.command(*wide.checker, r, {{15, 5, std::numbers::pi}, 0.0, 0.0}, route, cmd));
  EXPECT_NE(cmd.w, 0.0);  // turning on the spot
  EXPECT_EQ(cmd.v, 0.0);

  // Going forward, or standing, in between starts the count again.
  Recovery again;
  for (int k = 0; k < 60; ++k) again.watch(*wide.checker, r, backing, route);
  again.watch(*wide.checker, r, {{15, 5, std::numbers::pi}, 0.0, 0.0}, route);
  for (int k = 0; k < 60; ++k) again.watch(*wide.checker, r, backing, route);
  EXPECT_FALSE(again.active());

  // Backing away along a route that lies ahead of the robot's front (giving way) is not
  // driving it backwards.
  Recovery facing;
  for (int k = 0; k < 200; ++k) facing.watch(*wide.checker, r, {{15, 5, 0.0}, -0.3, 0.0}, route);
  EXPECT_FALSE(facing.active());
}

TEST(Recovery, NoRoomToTurnMeansBackingOn) {
  const OneRoadway narrow(0.9);  // the 1.0 x 0.6 m body cannot turn across it
  const RobotParams r;
  Recovery rec;
  for (int k = 0; k < 200; ++k) rec.watch(*narrow.checker, r, {{15, 5, std::numbers::pi}, -0.3, 0.0}, east_from_15());
  EXPECT_FALSE(rec.active());
}

}  // namespace
}  // namespace drift
