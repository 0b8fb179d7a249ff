#include "engine/local/safety_layer.hpp"

#include <gtest/gtest.h>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

struct World {
  OccupancyGrid grid{300, 100, 0.1};  // 30 m x 10 m, open
  DistanceField clearance{grid};
  FootprintChecker checker{grid, clearance, RobotParams{}.footprint};
};

// A disc moving at a constant velocity, predicted exactly.
PredictedDisc moving_disc(Point2 at, Point2 velocity, double radius, int steps, double dt) {
  PredictedDisc d;
  d.source = 1;
  d.now = at;
  d.radius_now = radius;
  for (int k = 0; k < steps; ++k) {
    d.at.push_back({at.x + velocity.x * (k + 1) * dt, at.y + velocity.y * (k + 1) * dt});
    d.radius.push_back(radius);
  }
  return d;
}

TEST(SafetyLayer, StopsACommandThatRunsIntoAPredictedMover) {
  const World w;
  const RobotParams r;
  const SafetyLayer layer(r, {});
  const RobotState s{{5, 5, 0}, 1.0, 0.0};
  // A person 1.5 m ahead of the robot's front, crossing its lane.
  const std::vector<PredictedDisc> person = {moving_disc({5 + 0.5 + 1.5, 4.0}, {0, 1.0}, 0.35, 60, 0.1)};
  const SafetyResult res = layer.filter(s, 1.0, 0.0, w.checker, person);
  EXPECT_EQ(res.action, SafetyAction::Stop);
  EXPECT_NEAR(res.v, 1.0 - r.a_v * r.dt, 1e-12);
  // It meets the person in about 1.2 s; braking from 1 m/s takes 2 s.
  EXPECT_LT(layer.time_to_collision(s, 1.0, 0.0, w.checker, person), 1.5);
  // Nothing in the way: the command passes.
  const SafetyResult free = layer.filter(s, 1.0, 0.0, w.checker, {});
  EXPECT_EQ(free.action, SafetyAction::None);
  EXPECT_EQ(free.v, 1.0);
  EXPECT_DOUBLE_EQ(free.ttc, SafetyParams{}.horizon);
}

TEST(SafetyLayer, NeverBlocksBackingAwayFromAVehicleClosingIn) {
  const World w;
  const RobotParams r;
  const SafetyLayer layer(r, {});
  const RobotState stopped{{10, 5, 0}, 0.0, 0.0};
  // A 4 m x 2 m vehicle (three discs) 3 m ahead, coming at 2 m/s.
  std::vector<PredictedDisc> vehicle;
  for (int i = -1; i <= 1; ++i) vehicle.push_back(moving_disc({10 + 0.5 + 3.0 + 2.0 + i * 1.33, 5}, {-2.0, 0}, 1.2, 60, 0.1));
  const double standing = layer.time_to_collision(stopped, 0.0, 0.0, w.checker, vehicle);
  // Reversing at full speed (-0.3 m/s): passed on, one acceleration step of it this period.
  const SafetyResult back = layer.filter(stopped, r.v_min, 0.0, w.checker, vehicle);
  EXPECT_GT(back.ttc, standing);
  EXPECT_NE(back.action, SafetyAction::Stop);
  EXPECT_DOUBLE_EQ(back.v, -r.a_v * r.dt);
  // Driving on towards it does no better than standing, which is hit too: stopped.
  EXPECT_EQ(layer.filter(stopped, 0.05, 0.0, w.checker, vehicle).action, SafetyAction::Stop);
}

TEST(SafetyLayer, SlowsInTheSlowZoneAndApproachesPeopleSlowly) {
  const World w;
  const RobotParams r;
  const SafetyLayer layer(r, {});
  const RobotState s{{5, 5, 0}, 1.0, 0.0};
  // A person standing 2.6 m ahead of the front: met in about 2.6 s at 1 m/s, beyond the
  // braking time and the stop margin (2.5 s), within the slow zone (3 s).
  const std::vector<PredictedDisc> ahead = {moving_disc({5 + 0.5 + 2.6 + 0.35, 5}, {0, 0}, 0.35, 60, 0.1)};
  const SafetyResult slow = layer.filter(s, 1.0, 0.0, w.checker, ahead);
  EXPECT_EQ(slow.action, SafetyAction::Slow);
  EXPECT_LT(slow.v, 1.0);
  // Beside the robot's path, 1 m off: not met, but close: approach speed.
  const std::vector<PredictedDisc> beside = {moving_disc({6.5, 5 + 0.3 + 1.0 + 0.35}, {0, 0}, 0.35, 60, 0.1)};
  const SafetyResult near = layer.filter({{5, 5, 0}, 0.5, 0.0}, 0.55, 0.0, w.checker, beside);
  EXPECT_EQ(near.action, SafetyAction::Approach);
  EXPECT_LE(near.v, 0.5);
}

TEST(SafetyLayer, BadParametersAreRejected) {
  SafetyParams p;
  p.slow_ttc = 4.0;  // beyond the horizon
  EXPECT_THROW(SafetyLayer(RobotParams{}, p), EngineError);
  p = {};
  p.approach_speed = 0;
  EXPECT_THROW(SafetyLayer(RobotParams{}, p), EngineError);
}

}  // namespace
}  // namespace drift
