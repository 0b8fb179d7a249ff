#include "engine/local/dwa_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/robot/footprint_gap.hpp"
#include "tests/support/geometry_check.hpp"

namespace drift {
namespace {

// An open 20 m x 10 m world, or one with walls; the DWA sees it through the clearance rule.
struct World {
  OccupancyGrid grid{200, 100, 0.1};
  DistanceField clearance{grid};
  FootprintChecker checker{grid, clearance, RobotParams{}.footprint};
  void wall(int x0, int x1, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) grid.set({x, y}, CellState::Occupied);
    }
    clearance = DistanceField(grid);
  }
};

DwaInput input_for(const World& w, RobotState s, Point2 goal) {
  DwaInput in;
  in.state = s;
  in.sub_goal = goal;
  in.world = &w.checker;
  return in;
}

RobotState advance_state(const RobotParams& r, RobotState s, const DwaChoice& c) {
  r.plant_rates(c.v, c.w, s.v, s.w);
  s.pose = {s.pose.x + s.v * r.dt * std::cos(s.pose.theta), s.pose.y + s.v * r.dt * std::sin(s.pose.theta),
            s.pose.theta + s.w * r.dt};
  return s;
}

TEST(DwaPlanner, TheCommandIsOnePeriodOfAccelerationFromNow) {
  const World w;
  const RobotParams r;
  const DwaPlanner dwa(r, {});
  RobotState s{{5, 5, 0}, 0.5, 0.2};
  const DwaChoice c = dwa.choose(input_for(w, s, {15, 5}));
  ASSERT_TRUE(c.admissible);
  EXPECT_LE(std::abs(c.v - s.v), r.a_v * r.dt + 1e-12);
  EXPECT_LE(std::abs(c.w - s.w), r.a_w * r.dt + 1e-12);
  EXPECT_LE(std::abs(c.w), r.w_limit(c.v) + 1e-12);
  EXPECT_GT(c.samples, 500);
  EXPECT_EQ(c.best.points.size(), 30u);  // 3 s at 0.1 s
}

TEST(DwaPlanner, RolloutsFromAStandstillAccelerateFarBeyondOnePeriod) {
  // The speeds ramp towards the target, so a candidate from rest is more than a 15 cm arc.
  const World w;
  const DwaPlanner dwa({}, {});
  const DwaChoice c = dwa.choose(input_for(w, {{5, 5, 0}, 0.0, 0.0}, {15, 5}));
  double longest = 0.0;
  for (const Trajectory& t : c.candidates) {
    if (!t.points.empty()) longest = std::max(longest, std::hypot(t.points.back().x - 5.0, t.points.back().y - 5.0));
  }
  EXPECT_GT(longest, 0.5);  // a constant-speed sample from rest covers 0.15 m
  EXPECT_GT(std::hypot(c.best.points.back().x - 5.0, c.best.points.back().y - 5.0), 0.5);
  EXPECT_NEAR(c.v, RobotParams{}.a_v * RobotParams{}.dt, 1e-12);
}

TEST(DwaPlanner, HeadsForTheGoalInTheOpenAndCruises) {
  const World w;
  const RobotParams r;
  const DwaPlanner dwa(r, {});
  RobotState s{{5, 5, 0}, 0.0, 0.0};
  for (int i = 0; i < 40; ++i) s = advance_state(r, s, dwa.choose(input_for(w, s, {15, 5})));
  EXPECT_GT(s.pose.x, 7.0);
  EXPECT_NEAR(s.pose.y, 5.0, 0.2);
  EXPECT_GT(s.v, 0.8);
}

TEST(DwaPlanner, ReversesOutOfADeadEndWhenTheGoalIsBehind) {
  // Walls 0.2 m beside both long sides and 0.3 m ahead: a box the chassis cannot turn in.
  World w;
  w.wall(0, 200, 0, 47);     // below y = 4.7
  w.wall(0, 200, 54, 100);   // above y = 5.4
  w.wall(57, 200, 47, 54);   // ahead, x >= 5.7
  const RobotParams r;
  const DwaPlanner dwa(r, {});
  RobotState s{{5.0, 5.05, 0}, 0.0, 0.0};
  for (int i = 0; i < 60; ++i) {
    const DwaChoice c = dwa.choose(input_for(w, s, {1.0, 5.05}));
    s = advance_state(r, s, c);
    ASSERT_FALSE(test::footprint_touches_grid(w.grid, r.footprint, s.pose)) << "step " << i;
  }
  EXPECT_LT(s.pose.x, 3.5);  // backed out towards the goal behind it
  EXPECT_LT(s.v, 0.0);
}

TEST(DwaPlanner, ARobotNearerAWallThanItsMarginCanStillDriveAway) {
  // 2 cm from the wall on its right: less than the 5 cm margin.
  World w;
  w.wall(0, 200, 0, 40);  // below y = 4.0
  const RobotParams r;
  const DwaPlanner dwa(r, {});
  RobotState s{{5.0, 4.0 + 0.3 + 0.02, 0}, 0.0, 0.0};
  ASSERT_FALSE(w.checker.fits(s.pose, r.margin));
  const DwaChoice c = dwa.choose(input_for(w, s, {15, 6}));
  EXPECT_TRUE(c.admissible);
  EXPECT_GT(c.v, 0.0);
}

TEST(DwaPlanner, NoAdmissibleTrajectoryMeetsAPredictedMovingObstacle) {
  const World w;
  const RobotParams r;
  DwaParams p;
  p.max_candidates_reported = 1000;
  const DwaPlanner predicted(r, p);
  DwaParams frozen_p = p;
  frozen_p.predict_moving = false;
  const DwaPlanner frozen(r, frozen_p);
  // A person at (12, 5) walking head-on at 0.8 m/s, predicted over the horizon and the
  // wait check; or frozen where they are seen.
  const int steps = static_cast<int>(std::lround((p.horizon + p.wait_check) / r.dt));
  const auto person_at = [](double t) { return Point2{12.0 - 0.8 * t, 5.0}; };
  const double radius = 0.35;
  PredictedDisc walking = frozen_disc(1, person_at(0), radius, steps);
  for (int k = 0; k < steps; ++k) walking.at[k] = person_at((k + 1) * r.dt);
  DwaInput in = input_for(w, {{5, 5, 0}, 0.8, 0.0}, {15, 5});
  in.movers = {walking};
  const DwaChoice c = predicted.choose(in);
  ASSERT_TRUE(c.admissible);
  int admissible = 0;
  for (const Trajectory& t : c.candidates) {
    if (!t.admissible) continue;
    ++admissible;
    // The footprint faces along the trajectory; it keeps clear of where the person will be.
    Point2 prev{5, 5};
    for (std::size_t k = 0; k < t.points.size(); ++k) {
      const double heading = std::atan2(t.points[k].y - prev.y, t.points[k].x - prev.x);
      const Pose2 pose{t.points[k].x, t.points[k].y, heading};
      EXPECT_GT(test::footprint_disc_gap(r.footprint, pose, person_at((k + 1) * r.dt), radius), 0.0);
      prev = t.points[k];
    }
  }
  EXPECT_GT(admissible, 0);
  // Frozen where it is seen, the person at (12, 5) leaves the straight runs ahead looking
  // safe; predicted, they end where the person walks over them. The same targets in the
  // same order: some are admissible frozen and not predicted.
  in.movers = {frozen_disc(1, person_at(0), radius, steps)};
  const DwaChoice f = frozen.choose(in);
  ASSERT_EQ(f.candidates.size(), c.candidates.size());
  int frozen_only = 0;
  for (std::size_t i = 0; i < c.candidates.size(); ++i) {
    ASSERT_EQ(f.candidates[i].v, c.candidates[i].v);
    frozen_only += f.candidates[i].admissible && !c.candidates[i].admissible;
  }
  EXPECT_GT(frozen_only, 0);
}

TEST(DwaPlanner, BrakesWhenEveryTrajectoryCollides) {
  World w;
  w.wall(58, 62, 0, 100);  // a wall right in front of a fast robot
  const RobotParams r;
  const DwaPlanner dwa(r, {});
  const DwaChoice c = dwa.choose(input_for(w, {{4.9, 5, 0}, 1.0, 0.0}, {15, 5}));
  EXPECT_FALSE(c.admissible);
  EXPECT_DOUBLE_EQ(c.v, 1.0 - r.a_v * r.dt);
}

TEST(DwaPlanner, DeviationTermPullsTowardsThePath) {
  const World w;
  LocalPathField field;
  const std::vector<Point2> path{{0, 6}, {20, 6}};  // the path runs 1 m to the left
  field.build(path, {5, 5}, 6.0, 0.1, 3.0);
  DwaParams improved;
  improved.deviation_weight = 2.0;
  const DwaPlanner with_dev({}, improved);
  const DwaPlanner classic({}, DwaParams::classic());
  DwaInput in = input_for(w, {{5, 5, 0}, 0.5, 0.0}, {15, 5});
  in.path_field = &field;
  EXPECT_GT(with_dev.choose(in).w, classic.choose(in).w);  // turns left, towards the path
}

TEST(DwaPlanner, InvalidParametersAreRejected) {
  RobotParams r;
  r.dt = 0.0;
  EXPECT_THROW(DwaPlanner(r, {}), EngineError);
  r = {};
  r.v_max = -1;
  EXPECT_THROW(DwaPlanner(r, {}), EngineError);
  DwaParams p;
  p.horizon = 0.05;  // shorter than dt
  EXPECT_THROW(DwaPlanner({}, p), EngineError);
  p = {};
  p.v_resolution = 1e-6;  // far too many samples
  EXPECT_THROW(DwaPlanner({}, p), EngineError);
  p = {};
  p.goal_weight = std::nan("");
  EXPECT_THROW(DwaPlanner({}, p), EngineError);
  p = {};
  p.target_window = 5.0;  // longer than the horizon
  EXPECT_THROW(DwaPlanner({}, p), EngineError);
}

}  // namespace
}  // namespace drift
