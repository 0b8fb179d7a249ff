#include "engine/local/safety_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

struct OpenWorld {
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
  d.velocity = velocity;
  for (int k = 0; k < steps; ++k) {
    d.at.push_back({at.x + velocity.x * (k + 1) * dt, at.y + velocity.y * (k + 1) * dt});
    d.radius.push_back(radius);
  }
  return d;
}

// A 4 m x 2 m vehicle centred at `at`, driving along x at `vx`: three discs along its body,
// as the tracker covers one.
std::vector<PredictedDisc> vehicle_discs(Point2 at, double vx) {
  std::vector<PredictedDisc> out;
  for (int i = -1; i <= 1; ++i) out.push_back(moving_disc({at.x + i * 1.33, at.y}, {vx, 0}, 1.2, 60, 0.1));
  return out;
}

TEST(SafetyLayer, StopsACommandThatRunsIntoAPredictedMover) {
  const OpenWorld w;
  const RobotParams r;
  const SafetyLayer layer(r, {});
  const RobotState s{{5, 5, 0}, 1.0, 0.0};
  // A person 1.5 m ahead of the robot's front, crossing its lane.
  const std::vector<PredictedDisc> person = {moving_disc({5 + 0.5 + 1.5, 4.0}, {0, 1.0}, 0.35, 60, 0.1)};
  const SafetyResult res = layer.filter(s, 1.0, 0.0, w.checker, person);
  EXPECT_EQ(res.action, SafetyAction::Stop);
  EXPECT_NEAR(res.v, 1.0 - r.a_brake * r.dt, 1e-12);  // an emergency stop
  // It meets the person in about 1.2 s; braking from 1 m/s takes 1 s, and the robot must
  // stand 0.8 s before.
  EXPECT_LT(layer.time_to_collision(s, 1.0, 0.0, w.checker, person), 1.5);
  // Nothing in the way: the command passes.
  const SafetyResult free = layer.filter(s, 1.0, 0.0, w.checker, {});
  EXPECT_EQ(free.action, SafetyAction::None);
  EXPECT_EQ(free.v, 1.0);
  EXPECT_DOUBLE_EQ(free.ttc, SafetyParams{}.horizon);
}

TEST(SafetyLayer, NeverBlocksBackingAwayFromAVehicleClosingIn) {
  const OpenWorld w;
  const RobotParams r;
  const SafetyLayer layer(r, {});
  const RobotState stopped{{10, 5, 0}, 0.0, 0.0};
  // A 4 m x 2 m vehicle (three discs) 3 m ahead, coming at 2 m/s.
  const std::vector<PredictedDisc> vehicle = vehicle_discs({10 + 0.5 + 3.0 + 2.0, 5}, -2.0);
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
  const OpenWorld w;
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

TEST(SafetyLayer, PassesOnlyWhatLeavesTheRobotStandingBeforeAContact) {
  // Passive safety: a command is passed on only if braking straight after it brings the
  // robot to rest stop_margin before any predicted contact.
  const OpenWorld w;
  const RobotParams r;
  const SafetyLayer layer(r, {});
  // A vehicle (three discs) closing in from behind at 2 m/s, 2.5 m behind the robot's back,
  // on a robot driving on at 0.6 m/s.
  const RobotState driving{{15, 5, 0}, 0.6, 0.0};
  const std::vector<PredictedDisc> behind = vehicle_discs({15 - 0.5 - 2.5 - 2.0, 5}, 2.0);
  // Driving on meets it later than braking does (the old rule let such a command through as
  // an escape), but the robot would still be moving when it is hit: stopped.
  EXPECT_GT(layer.time_to_collision(driving, 0.6, 0.0, w.checker, behind),
            layer.time_to_collision(driving, 0.0, 0.0, w.checker, behind));
  EXPECT_FALSE(layer.passively_safe(driving, 0.6, 0.0, w.checker, behind));
  EXPECT_EQ(layer.filter(driving, 0.6, 0.0, w.checker, behind).action, SafetyAction::Stop);
  // Far enough behind (9 m), braking would stand in time: the command passes.
  const std::vector<PredictedDisc> far = vehicle_discs({15 - 0.5 - 9.0 - 2.0, 5}, 2.0);
  EXPECT_TRUE(layer.passively_safe(driving, 0.6, 0.0, w.checker, far));
  EXPECT_NE(layer.filter(driving, 0.6, 0.0, w.checker, far).action, SafetyAction::Stop);

  // A person walking slowly right at the robot's side (within the robot's margin of the room
  // kept round them): turning on the spot, or edging along them, is not passed; moving
  // straight away from them is. Beside a person standing still, turning on the spot is
  // checked as any move is, and passes.
  const RobotState standing{{10, 5, 0}, 0.0, 0.0};
  const std::vector<PredictedDisc> beside = {moving_disc({10, 5 + 0.3 + 0.35 + 0.02}, {0.3, 0}, 0.35, 60, 0.1)};
  const std::vector<PredictedDisc> still = {moving_disc({10, 5 + 0.3 + 0.35 + 0.02}, {0, 0}, 0.35, 60, 0.1)};
  EXPECT_TRUE(layer.passively_safe(standing, 0.0, 0.2, w.checker, still));
  EXPECT_EQ(layer.filter(standing, 0.0, 1.0, w.checker, beside).action, SafetyAction::Stop);
  EXPECT_EQ(layer.filter(standing, 0.0, 1.0, w.checker, beside).w, 0.0);
  EXPECT_FALSE(layer.passively_safe(standing, 0.1, 0.0, w.checker, beside));
  const RobotState facing_away{{10, 5, -std::numbers::pi / 2}, 0.0, 0.0};
  EXPECT_TRUE(layer.passively_safe(facing_away, 0.1, 0.0, w.checker, beside));
}

TEST(SafetyLayer, TheSpreadAllowsForAMoverLeavingItsTrack) {
  // A vehicle coming head-on at 2 m/s from 4 m ahead, predicted to pass 1.2 m beside the robot's lane: with
  // no spread the robot drives on; with the default spread (half its speed every second) the
  // vehicle might swing into the lane, and the robot stops for it.
  const OpenWorld w;
  const RobotParams r;
  const RobotState s{{5, 5, 0}, 1.0, 0.0};
  const std::vector<PredictedDisc> vehicle = vehicle_discs({5 + 0.5 + 4.0 + 2.0, 5 + 0.3 + 1.2 + 1.2}, -2.0);
  SafetyParams none;
  none.spread = 0.0;
  none.reach = 0.0;  // (the reach is its own test)
  EXPECT_TRUE(SafetyLayer(r, none).passively_safe(s, 1.0, 0.0, w.checker, vehicle));
  EXPECT_FALSE(SafetyLayer(r, {}).passively_safe(s, 1.0, 0.0, w.checker, vehicle));
  EXPECT_EQ(SafetyLayer(r, {}).filter(s, 1.0, 0.0, w.checker, vehicle).action, SafetyAction::Stop);
}

TEST(SafetyLayer, TheReachAllowsForAVehicleTurningIntoTheRobotsLane) {
  // A vehicle coming the other way at 2 m/s in the next lane, its body 3 m beside the
  // robot's side and 2 m ahead of its front: its track passes the robot, and the spread
  // (1 m a second) does not bring it in. Going any way ahead at its speed, it could turn
  // into the robot's lane before the robot, braking, stood for 0.8 s: the robot stops. One
  // that has passed (behind the robot, going away) does not stop it.
  const OpenWorld w;
  const RobotParams r;
  const RobotState s{{10, 7, 0}, 1.0, 0.0};
  const std::vector<PredictedDisc> oncoming = vehicle_discs({10 + 0.5 + 2.0 + 2.0, 7 - 0.3 - 3.0 - 1.0}, -2.0);
  SafetyParams no_reach;
  no_reach.reach = 0.0;
  EXPECT_TRUE(SafetyLayer(r, no_reach).passively_safe(s, 1.0, 0.0, w.checker, oncoming));
  const SafetyLayer layer(r, {});
  EXPECT_FALSE(layer.passively_safe(s, 1.0, 0.0, w.checker, oncoming));
  EXPECT_EQ(layer.filter(s, 1.0, 0.0, w.checker, oncoming).action, SafetyAction::Stop);
  const std::vector<PredictedDisc> passed = vehicle_discs({10 - 0.5 - 1.0 - 2.0, 7 - 0.3 - 3.0 - 1.0}, -2.0);
  EXPECT_TRUE(SafetyLayer(r, no_reach).passively_safe(s, 1.0, 0.0, w.checker, passed));
  EXPECT_TRUE(layer.passively_safe(s, 1.0, 0.0, w.checker, passed));
  EXPECT_EQ(layer.filter(s, 1.0, 0.0, w.checker, passed).action, SafetyAction::None);
}

TEST(SafetyLayer, AfterAStopTheRobotStandsUntilTheWayHasBeenClearForAWhile) {
  const RobotParams r;
  const SafetyParams p;  // resume_after 0.5 s: 5 periods
  ResumeHold hold(r, p);
  const RobotState standing{{10, 5, 0}, 0.0, 0.0};
  SafetyResult stop;
  stop.action = SafetyAction::Stop;
  SafetyResult go;
  go.v = 0.05;
  go.ttc = p.horizon;
  EXPECT_EQ(hold.apply(standing, stop).action, SafetyAction::Stop);
  for (int k = 0; k < 5; ++k) {
    const SafetyResult held = hold.apply(standing, go);
    EXPECT_EQ(held.action, SafetyAction::Stop) << k;
    EXPECT_EQ(held.v, 0.0);
  }
  EXPECT_EQ(hold.apply(standing, go).v, 0.05);  // clear for 0.5 s: it goes
  EXPECT_EQ(hold.apply(standing, go).v, 0.05);
  // A stop, then a clear period, then a stop again: the count starts again.
  hold.apply(standing, stop);
  hold.apply(standing, go);
  hold.apply(standing, stop);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(hold.apply(standing, go).v, 0.0) << k;
  // An escape (backing away from a vehicle closing in) is never held.
  hold.apply(standing, stop);
  SafetyResult escape = go;
  escape.v = -0.05;
  escape.escaping = true;
  EXPECT_EQ(hold.apply(standing, escape).v, -0.05);
  // Nor is a robot still moving (the layer itself slows it).
  hold.apply(standing, stop);
  EXPECT_EQ(hold.apply({{10, 5, 0}, 0.4, 0.0}, go).v, 0.05);
  // With resume_after 0 nothing is held.
  SafetyParams none;
  none.resume_after = 0.0;
  ResumeHold no_hold(r, none);
  no_hold.apply(standing, stop);
  EXPECT_EQ(no_hold.apply(standing, go).v, 0.05);
}

TEST(SafetyLayer, BadParametersAreRejected) {
  SafetyParams p;
  p.slow_ttc = 4.0;  // beyond the horizon
  EXPECT_THROW(SafetyLayer(RobotParams{}, p), EngineError);
  p = {};
  p.approach_speed = 0;
  EXPECT_THROW(SafetyLayer(RobotParams{}, p), EngineError);
  p = {};
  p.spread = -0.1;
  EXPECT_THROW(SafetyLayer(RobotParams{}, p), EngineError);
  p = {};
  p.reach = std::nan("");
  EXPECT_THROW(SafetyLayer(RobotParams{}, p), EngineError);
  p = {};
  p.resume_after = -1.0;
  EXPECT_THROW(SafetyLayer(RobotParams{}, p), EngineError);
  RobotParams weak_brake;
  weak_brake.a_brake = 0.4;  // below the ordinary deceleration
  EXPECT_THROW(SafetyLayer(weak_brake, {}), EngineError);
}

}  // namespace
}  // namespace drift
