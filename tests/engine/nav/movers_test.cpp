#include "engine/nav/movers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace drift {
namespace {

// An L of roadway at 0.1 m: east-west along y in [4, 8] m, and a side roadway going south
// from it along x in [20, 24] m. Rock elsewhere: the corner at (20, 4) hides the side roadway
// from the main one.
OccupancyGrid l_junction() {
  OccupancyGrid g(300, 100, 0.1, {}, CellState::Occupied);
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 300; ++x) {
      const double px = (x + 0.5) * 0.1, py = (y + 0.5) * 0.1;
      if ((py > 4.0 && py < 8.0 && px > 1.0 && px < 29.0) || (px > 20.0 && px < 24.0 && py > 0.2 && py < 8.0)) {
        g.set({x, y}, CellState::Free);
      }
    }
  }
  return g;
}

// A mover standing at `at` with `radius`.
Movers standing_at(Point2 at, double radius) {
  MovingObstacle o;
  o.id = 3;
  o.start = at;
  o.radius = radius;
  Movers m;
  m.add_scripted(o);
  return m;
}

TEST(Movers, AMoverIsSeenByAnyPartOfItInSight) {
  const OccupancyGrid g = l_junction();
  const Pose2 robot{15.0, 6.0, 0.0};
  // Its middle behind the corner, as the robot sees it, but its rim out in the main roadway's
  // line of sight: seen (a lidar sees what of it sticks out).
  const Point2 hidden{20.6, 3.2};
  ASSERT_FALSE(line_of_sight(g, {robot.x, robot.y}, hidden));
  EXPECT_EQ(standing_at(hidden, 0.6).sensed(0.0, robot, 10.0, g).size(), 1u);
  // Wholly behind the corner: not seen.
  EXPECT_TRUE(standing_at({21.0, 1.5}, 0.35).sensed(0.0, robot, 10.0, g).empty());
  // In plain sight but out of range: not seen.
  EXPECT_TRUE(standing_at({28.0, 6.0}, 0.35).sensed(0.0, {5.0, 6.0, 0.0}, 10.0, g).empty());
}

TEST(Movers, TheOutlineOfAVehicleIsItsCornersAndTheMiddlesOfItsSides) {
  Sighting s;
  s.rectangle = true;
  s.length = 4.0;
  s.width = 2.0;
  s.pose = {10.0, 5.0, std::numbers::pi / 2};  // heading +y
  const std::vector<Point2> pts = outline_points(s);
  ASSERT_EQ(pts.size(), 8u);
  double top = -1e9, right = -1e9;
  for (const Point2 q : pts) {
    top = std::max(top, q.y);
    right = std::max(right, q.x);
  }
  EXPECT_NEAR(top, 7.0, 1e-9);    // the front bumper, half its length ahead
  EXPECT_NEAR(right, 11.0, 1e-9);  // half its width to the side
  Sighting d;
  d.radius = 0.35;
  d.pose = {1.0, 2.0, 0.0};
  for (const Point2 q : outline_points(d)) EXPECT_NEAR(std::hypot(q.x - 1.0, q.y - 2.0), 0.35, 1e-9);
}

}  // namespace
}  // namespace drift
