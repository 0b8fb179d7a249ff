#include "engine/local/obstacles.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

TEST(MovingObstacle, ConstantVelocityAndStartTime) {
  MovingObstacle o;
  o.start = {1, 2};
  o.velocity = {0.5, -1.0};
  o.start_time = 2.0;
  EXPECT_EQ(o.position_at(1.0), (Point2{1, 2}));
  const Point2 p = o.position_at(4.0);
  EXPECT_DOUBLE_EQ(p.x, 2.0);
  EXPECT_DOUBLE_EQ(p.y, 0.0);
}

TEST(MovingObstacle, WaypointsStopAtTheLastOrLoop) {
  MovingObstacle o;
  o.start = {0, 0};
  o.waypoints = {{4, 0}, {4, 3}};
  o.speed = 1.0;
  EXPECT_NEAR(o.position_at(2.0).x, 2.0, 1e-12);
  EXPECT_NEAR(o.position_at(5.0).y, 1.0, 1e-12);
  EXPECT_EQ(o.position_at(100.0), (Point2{4, 3}));
  o.loop = true;  // 4 + 3 + 5 = 12 m round
  EXPECT_NEAR(o.position_at(14.0).x, 2.0, 1e-9);
}

TEST(StaticObstacle, BurnsCirclesAndPolygons) {
  OccupancyGrid g(20, 20, 0.5);
  StaticObstacle c;
  c.centre = {5, 5};
  c.radius = 1.0;
  burn_into(g, c);
  EXPECT_FALSE(g.is_free_at({5.1, 5.1}));
  EXPECT_TRUE(g.is_free_at({6.6, 5.0}));
  StaticObstacle p;
  p.is_polygon = true;
  p.polygon = {{1, 1}, {3, 1}, {3, 2}, {1, 2}};
  burn_into(g, p);
  EXPECT_FALSE(g.is_free_at({2.0, 1.5}));
  EXPECT_TRUE(g.is_free_at({2.0, 2.6}));
}

TEST(Obstacles, BadValuesAreRejected) {
  StaticObstacle c;
  c.radius = -1;
  EXPECT_THROW(validate(c), EngineError);
  c.radius = 1;
  c.centre = {std::nan(""), 0};
  EXPECT_THROW(validate(c), EngineError);
  StaticObstacle p;
  p.is_polygon = true;
  p.polygon = {{0, 0}, {1, 1}};
  EXPECT_THROW(validate(p), EngineError);
  MovingObstacle m;
  m.velocity = {INFINITY, 0};
  EXPECT_THROW(validate(m), EngineError);
  m.velocity = {0, 0};
  m.radius = 0;
  EXPECT_THROW(validate(m), EngineError);
  m.radius = 0.3;
  m.speed = 1.0;  // speed without waypoints
  EXPECT_THROW(validate(m), EngineError);
}

}  // namespace
}  // namespace drift
