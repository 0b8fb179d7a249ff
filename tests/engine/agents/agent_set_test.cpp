#include "engine/agents/agent_set.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/ros_map_io.hpp"

namespace drift {
namespace {

const PlanningMap& demo() {
  static const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/demo.yaml"), {});
  return map;
}

AgentRouter router() { return AgentRouter(demo().grid(), demo().clearance(), &demo().penalty()); }

std::string error_of(const AgentSpec& a) {
  try {
    AgentSet set({a}, router());
  } catch (const EngineError& e) {
    return e.what();
  }
  return "";
}

TEST(Agents, AMinerWalksTheRoadwayNeverThroughRock) {
  // From the start of the demo's lower roadway to the far end of the upper one: the straight
  // line between them crosses rock; the miner's path does not.
  AgentSpec a;
  a.id = 1;
  a.route = {{4, 11.5}, {76, 31.5}};
  AgentSet set({a}, router());
  const OccupancyGrid& g = demo().grid();
  for (const Point2& p : set.path(0)) {
    ASSERT_TRUE(g.is_free_at(p)) << p.x << ", " << p.y;
    EXPECT_GE(demo().clearance().at(*g.cell_at(p)), a.radius);
  }
  // It walks at its speed and arrives.
  double t = 0;
  while (!set.state(0).finished && t < 200) set.step(t, 0.1, {0, 0, 0}, router()), t += 0.1;
  EXPECT_TRUE(set.state(0).finished);
  EXPECT_NEAR(set.state(0).pose.x, 76, 0.01);
  EXPECT_GT(t, 80.0 / a.speed);  // the roadway is longer than the straight line
}

TEST(Agents, TurnAsPeopleAndVehiclesDoNotOnTheSpot) {
  // From the lower roadway up the switchbacks to the upper one: a cell path turns in
  // 45-degree steps; a person's heading changes smoothly and a vehicle's body swings round
  // between its axles, a little each step, and neither leaves the free cells.
  AgentSpec miner;
  miner.id = 1;
  miner.route = {{4, 11.5}, {76, 31.5}};
  AgentSpec vehicle;
  vehicle.id = 2;
  vehicle.kind = AgentKind::Vehicle;
  vehicle.speed = 2.0;
  vehicle.width = 1.2, vehicle.length = 2.4;  // a utility car, for the demo's narrow roadways
  vehicle.route = miner.route;
  AgentSet set({miner, vehicle}, router());
  const OccupancyGrid& g = demo().grid();
  int jerks[2] = {0, 0};  // steps that turn it by more than half a radian
  Pose2 last[2] = {set.state(0).pose, set.state(1).pose};
  for (int k = 0; k < 1200 && !(set.state(0).finished && set.state(1).finished); ++k) {
    set.step(k * 0.1, 0.1, {0, 0, 0}, router());
    for (std::size_t i = 0; i < 2; ++i) {
      const Pose2 p = set.state(i).pose;
      ASSERT_TRUE(g.is_free_at({p.x, p.y})) << i << ": " << p.x << ", " << p.y;
      jerks[i] += std::abs(std::remainder(p.theta - last[i].theta, 2 * M_PI)) > 0.5;
      last[i] = p;
    }
  }
  EXPECT_TRUE(set.state(0).finished && set.state(1).finished);
  // A hairpin or two turns that fast, not a staircase's every other step.
  EXPECT_LE(jerks[0], 6) << "the miner";
  EXPECT_LE(jerks[1], 2) << "the vehicle";
}

TEST(Agents, KeepToTheirSide) {
  // Along the lower roadway eastwards, keeping right (south); then the same to the left.
  AgentSpec right;
  right.id = 1;
  right.route = {{6, 11.5}, {20, 11.0}};
  AgentSpec left = right;
  left.id = 2;
  left.side = AgentSide::Left;
  AgentSpec centre = right;
  centre.id = 3;
  centre.side = AgentSide::Centre;
  AgentSet set({right, left, centre}, router());
  auto mean_y = [&](std::size_t i) {
    double sum = 0;
    int n = 0;
    for (const Point2& p : set.path(i)) {
      if (p.x > 9 && p.x < 17) sum += p.y, ++n;
    }
    return sum / n;
  };
  EXPECT_LT(mean_y(0), mean_y(2) - 0.3);
  EXPECT_GT(mean_y(1), mean_y(2) + 0.3);
}

TEST(Agents, AYieldingMinerStopsForTheRobotAheadAndANonReactiveOneDoesNot) {
  AgentSpec a;
  a.id = 1;
  a.route = {{4, 11.5}, {12, 10.8}};  // the demo's lower roadway, westwards
  a.side = AgentSide::Centre;
  AgentSpec yielding = a;
  yielding.behaviour = AgentBehaviour::Yielding;
  AgentSet worst({a}, router()), polite({yielding}, router());
  const Pose2 robot{10, 11.0, M_PI};  // standing 6 m ahead of them
  for (int k = 0; k < 80; ++k) {
    worst.step(k * 0.1, 0.1, robot, router());
    polite.step(k * 0.1, 0.1, robot, router());
  }
  EXPECT_GT(worst.state(0).pose.x, 10.5);   // walked on through
  EXPECT_LT(polite.state(0).pose.x, 9.0);   // stopped short of the robot
  EXPECT_NEAR(polite.state(0).speed, 0.0, 1e-9);
}

// How far p is off the agent's path [m].
double off_path(const AgentSet& set, std::size_t i, Point2 p) {
  const std::vector<Point2>& path = set.path(i);
  double best = 1e9;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) best = std::min(best, point_segment_distance(p, path[k], path[k + 1]));
  return best;
}

TEST(Agents, AYieldingMinerStepsAsideAwayFromTheRobotAndBackOnceItHasPassed) {
  AgentSpec a;
  a.id = 1;
  a.route = {{4, 11.5}, {14, 11.0}};  // the demo's lower roadway, eastwards
  a.side = AgentSide::Centre;
  a.behaviour = AgentBehaviour::Yielding;
  AgentSet set({a}, router());
  // The robot stands in the roadway ahead of them, a little to their left.
  const Pose2 robot{10, 11.6, M_PI};
  for (int k = 0; k < 80; ++k) set.step(k * 0.1, 0.1, robot, router());
  const Pose2 waiting = set.state(0).pose;
  EXPECT_NEAR(set.state(0).speed, 0.0, 1e-9);
  EXPECT_GT(off_path(set, 0, {waiting.x, waiting.y}), 0.5);  // stepped aside
  EXPECT_LT(waiting.y, 11.0);                                 // to their right, away from the robot
  EXPECT_TRUE(router().fits(a, {waiting.x, waiting.y}));       // and still in the roadway
  // The robot has gone by (it is behind them now): back onto the path, and on to its end.
  const Pose2 passed{2, 11.5, M_PI};
  for (int k = 80; k < 300; ++k) set.step(k * 0.1, 0.1, passed, router());
  EXPECT_TRUE(set.state(0).finished);
  EXPECT_LT(off_path(set, 0, {set.state(0).pose.x, set.state(0).pose.y}), 1e-6);
  // A non-reactive miner never leaves the path.
  a.behaviour = AgentBehaviour::NonReactive;
  AgentSet worst({a}, router());
  for (int k = 0; k < 80; ++k) {
    worst.step(k * 0.1, 0.1, robot, router());
    EXPECT_LT(off_path(worst, 0, {worst.state(0).pose.x, worst.state(0).pose.y}), 1e-6);
  }
}

TEST(Agents, AYieldingVehicleKeepsItsHeadway) {
  AgentSpec v;
  v.id = 1;
  v.kind = AgentKind::Vehicle;
  v.speed = 2.5;
  v.behaviour = AgentBehaviour::Yielding;
  v.side = AgentSide::Centre;
  v.route = {{30, 16.8}, {45, 19.0}};  // the demo's middle roadway, eastwards
  AgentSet set({v}, router());
  const Pose2 robot{42, 18.7, 0};
  for (int k = 0; k < 200; ++k) set.step(k * 0.1, 0.1, robot, router());
  const double gap = std::hypot(robot.x - set.state(0).pose.x, robot.y - set.state(0).pose.y) - 0.5 * v.length;
  EXPECT_GT(gap, 2.5);
  EXPECT_LT(set.state(0).speed, 0.1);
}

TEST(Agents, BadAgentsNameTheirIndexAndProblem) {
  AgentSpec a;
  a.id = 1;
  a.route = {{4, 11.5}, {1, 1}};  // into rock
  EXPECT_NE(error_of(a).find("agents[0]: route point 1 is in rock"), std::string::npos) << error_of(a);
  a.route = {{4, 11.5}};
  EXPECT_NE(error_of(a).find("2 to 64 points"), std::string::npos);
  a.route = {{4, 11.5}, {20, 11}};
  a.speed = 0;
  EXPECT_NE(error_of(a).find("speed must be above 0"), std::string::npos);
  a.speed = std::nan("");
  EXPECT_NE(error_of(a).find("speed must be above 0"), std::string::npos);
  a.speed = 1;
  a.route = {{4, 11.5}, {500, 11}};
  EXPECT_NE(error_of(a).find("outside the map"), std::string::npos);
  // A vehicle does not fit where a person does.
  AgentSpec v;
  v.kind = AgentKind::Vehicle;
  v.route = {{4, 11.5}, {4, 10.0}};
  EXPECT_NE(error_of(v).find("a vehicle does not fit there"), std::string::npos) << error_of(v);
}

TEST(Agents, AreDeterministic) {
  AgentSpec a;
  a.id = 1;
  a.route = {{4, 11.5}, {76, 31.5}};
  a.behaviour = AgentBehaviour::Yielding;
  AgentSet x({a}, router()), y({a}, router());
  for (int k = 0; k < 300; ++k) {
    const Pose2 robot{10 + 0.05 * k, 11.5, 0};
    x.step(k * 0.1, 0.1, robot, router());
    y.step(k * 0.1, 0.1, robot, router());
    ASSERT_EQ(x.state(0).pose.x, y.state(0).pose.x);
    ASSERT_EQ(x.state(0).pose.y, y.state(0).pose.y);
  }
}

}  // namespace
}  // namespace drift
