#include "engine/local/dwa_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"
#include "tests/support/geometry_check.hpp"

namespace drift {
namespace {

struct World {
  OccupancyGrid grid{200, 100, 0.1};  // 20 m x 10 m, open
  DistanceField clearance{grid};
};

DwaInput input_for(const World& w, RobotState s, Point2 goal) {
  DwaInput in;
  in.state = s;
  in.sub_goal = goal;
  in.grid = &w.grid;
  in.clearance = &w.clearance;
  return in;
}

TEST(DwaPlanner, SamplesStayInsideTheDynamicWindow) {
  const World w;
  const RobotParams r;
  const DwaPlanner dwa(r, {});
  RobotState s{{5, 5, 0}, 0.5, 0.2};
  const DwaChoice c = dwa.choose(input_for(w, s, {15, 5}));
  ASSERT_TRUE(c.admissible);
  EXPECT_LE(std::abs(c.v - s.v), r.a_v * r.dt + 1e-12);
  EXPECT_LE(std::abs(c.w - s.w), r.a_w * r.dt + 1e-12);
  EXPECT_GT(c.samples, 20);
  EXPECT_EQ(c.best.points.size(), 30u);  // 3 s at 0.1 s
}

TEST(DwaPlanner, HeadsForTheGoalInTheOpen) {
  const World w;
  const DwaPlanner dwa({}, {});
  RobotState s{{5, 5, 0}, 0.0, 0.0};
  for (int i = 0; i < 30; ++i) {
    const DwaChoice c = dwa.choose(input_for(w, s, {15, 5}));
    s.pose = {s.pose.x + c.v * 0.1 * std::cos(s.pose.theta), s.pose.y + c.v * 0.1 * std::sin(s.pose.theta),
              s.pose.theta + c.w * 0.1};
    s.v = c.v;
    s.w = c.w;
  }
  EXPECT_GT(s.pose.x, 6.0);
  EXPECT_NEAR(s.pose.y, 5.0, 0.2);
  EXPECT_GT(s.v, 0.8);
}

TEST(DwaPlanner, NoAdmissibleTrajectoryTouchesAMovingObstacleWhenPredicted) {
  const World w;
  DwaParams p;
  p.predict_moving = true;
  const DwaPlanner dwa({}, p);
  MovingObstacle person;
  person.start = {9, 5};
  person.velocity = {-0.8, 0};  // walking head-on
  DwaInput in = input_for(w, {{5, 5, 0}, 0.8, 0.0}, {15, 5});
  in.sensed = {&person};
  const DwaChoice c = dwa.choose(in);
  for (const Trajectory& t : c.candidates) {
    if (!t.admissible) continue;
    for (std::size_t k = 0; k < t.points.size(); ++k) {
      const Point2 o = person.position_at((k + 1) * 0.1);
      EXPECT_GT(std::hypot(t.points[k].x - o.x, t.points[k].y - o.y), 0.6 + 0.3) << "step " << k;
    }
  }
  // The chosen trajectory keeps clear of where the person will be.
  for (std::size_t k = 0; k < c.best.points.size() && c.admissible; ++k) {
    const Point2 o = person.position_at((k + 1) * 0.1);
    EXPECT_GT(std::hypot(c.best.points[k].x - o.x, c.best.points[k].y - o.y), 0.6 + 0.3);
  }
}

TEST(DwaPlanner, BrakesWhenEveryTrajectoryCollides) {
  World w;
  // A wall right in front of a fast robot.
  for (int y = 0; y < 100; ++y) {
    for (int x = 58; x < 62; ++x) w.grid.set({x, y}, CellState::Occupied);
  }
  w.clearance = DistanceField(w.grid);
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
}

}  // namespace
}  // namespace drift
