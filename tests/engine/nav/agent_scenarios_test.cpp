// People and vehicles in the roadway with the robot: the robot's steady speed, the safety
// layer in a run, agents on the demo routes, and fault.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/grid/ros_map_io.hpp"
#include "engine/nav/scenario_generator.hpp"
#include "engine/nav/simulation.hpp"
#include "tests/support/geometry_check.hpp"

namespace drift {
namespace {

const PlanningMap& map_named(const char* name) {
  static std::map<std::string, std::unique_ptr<PlanningMap>> maps;
  auto& m = maps[name];
  if (!m) m = std::make_unique<PlanningMap>(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + name + ".yaml"), PlanningMapParams{});
  return *m;
}

struct AgentRun {
  std::vector<Frame> frames;
  RunMetrics metrics;
};

AgentRun run_agents(const PlanningMap& map, const Scenario& s, const SimulationParams& p = {}) {
  Simulation sim(map, s, p);
  AgentRun r;
  while (!sim.done()) r.frames.push_back(sim.step());
  r.metrics = sim.metrics();
  return r;
}

TEST(Agents, OnAFreeRoadwayTheRobotCruises) {
  // mine_b end to end, no obstacles: no dip in speed where a sub-goal would have been.
  Scenario s;
  s.start = {4.05, 12.55, 0.0};
  s.goal = {195.95, 82.05};
  const AgentRun r = run_agents(map_named("mine_b"), s);
  ASSERT_EQ(r.metrics.status, RunStatus::Reached);
  const double end = r.metrics.time_to_goal_s;
  double sum = 0, sq = 0;
  int n = 0, slow = 0;
  for (const Frame& f : r.frames) {
    if (f.t < 10.0 || f.t > end - 10.0) continue;
    sum += f.v, sq += f.v * f.v, ++n;
    slow += f.v < 0.9 * RobotParams{}.v_max;
  }
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sq / n - mean * mean));
  std::printf("[ numbers  ] steady speed on mine_b: mean %.3f m/s, sd %.3f m/s, below 0.9 v_max %.1f %% of %d frames, %.1f s\n",
              mean, sd, 100.0 * slow / n, n, end);
  EXPECT_LE(sd, 0.04);
  EXPECT_LE(slow, n / 10);
}

TEST(Agents, AMinerSteppingOutInFrontIsStoppedForWithoutContact) {
  // The demo's lower roadway; the robot drives east at full speed; a miner standing at the
  // roadway's edge steps across it 1.5 m in front of the robot at 1 m/s.
  Scenario s;
  s.start = {4, 11.5, 0.0};
  s.goal = {22, 11.0};
  // Where the robot's front is after 6 s of the free run (at full speed), and its lane there.
  const AgentRun free = run_agents(map_named("demo"), s);
  const Frame& at = free.frames[60];
  const double ahead = at.pose.x + 0.5 + 1.5 + 0.35;
  AgentSpec miner;
  miner.id = 7;
  miner.kind = AgentKind::Miner;
  miner.speed = 1.0;
  miner.side = AgentSide::Centre;
  miner.route = {{ahead, at.pose.y + 1.2}, {ahead, at.pose.y - 1.2}};
  miner.start_time = at.t;
  s.agents = {miner};
  const AgentRun r = run_agents(map_named("demo"), s);
  EXPECT_EQ(r.metrics.status, RunStatus::Reached) << to_string(r.metrics.status);
  EXPECT_EQ(r.metrics.collisions_at_fault + r.metrics.collisions_not_at_fault, 0);
  double slowest = 1.0;
  bool stopped = false;
  for (const Frame& f : r.frames) {
    if (f.t > at.t && f.t < at.t + 4.0) slowest = std::min(slowest, f.v);
    stopped = stopped || f.safety == SafetyAction::Stop || f.safety == SafetyAction::Slow;
  }
  EXPECT_LT(slowest, 0.3);
  EXPECT_TRUE(stopped);
  std::printf("[ numbers  ] miner stepping out 1.5 m ahead: slowest %.2f m/s, least gap %.2f m\n", slowest,
              r.metrics.min_obstacle_distance_m);
}

TEST(Agents, AMinerHeadOnAndAVehicleAtAJunctionOnTheDemoRoute) {
  Scenario s;
  s.start = {4, 11.5, 0.0};
  s.goal = {76, 31.5};
  const PlanningMap& map = map_named("demo");
  const auto route = Simulation::plan_global_route(map, s, {});
  const double len = route_length(route);
  s.agents.push_back(miner_head_on(map, route, 0.5 * len, 1.2, 1));
  s.agents.push_back(vehicle_at_junction(map, route, widest_point(map, route, 0.3 * len, 0.8 * len), 0.85, 2));
  const AgentRun r = run_agents(map, s);
  EXPECT_EQ(r.metrics.status, RunStatus::Reached) << to_string(r.metrics.status);
  EXPECT_EQ(r.metrics.collisions_at_fault, 0);
  // The agents kept to free cells and met the robot.
  double closest_miner = 1e9;
  for (const Frame& f : r.frames) {
    for (const AgentState& a : f.agents) {
      ASSERT_TRUE(map.grid().is_free_at({a.pose.x, a.pose.y})) << a.id << " at t " << f.t;
      if (a.id == 1) closest_miner = std::min(closest_miner, std::hypot(a.pose.x - f.pose.x, a.pose.y - f.pose.y));
    }
  }
  EXPECT_LT(closest_miner, 3.0);
  std::printf("[ numbers  ] demo with a miner head-on and a vehicle at a junction: %s in %.1f s, closest miner %.2f m, "
              "waited %.1f s, contacts %d at fault / %d not\n",
              to_string(r.metrics.status), r.metrics.time_s, closest_miner, r.metrics.waited_s,
              r.metrics.collisions_at_fault, r.metrics.collisions_not_at_fault);
}

TEST(Agents, ARobotBesideAParkedYieldingVehicleTurnsAwaySlowlyAndArrives) {
  // The Foxglove suite's demo run (tests/foxglove/data/agents.json): the robot comes to stand
  // beside a vehicle parked at a junction until t = 70 s (then yielding, so it waits for the
  // robot), and its new route starts behind it. The safety layer lets the turn on the spot
  // creep round (slowed, not held back); treating that as held back left it standing for good.
  Scenario s;
  s.start = {4, 11.5, 0.0};
  s.goal = {76, 31.5};
  s.statics = {{1, false, {21.9, 14.4}, 0.25, {}}};
  MovingObstacle heap;
  heap.id = 2;
  heap.start = {43.5, 33.4};
  s.moving = {heap};
  AgentSpec miner;
  miner.id = 3;
  miner.route = {{27.35, 28.05}, {54.55, 35.15}};
  miner.speed = 0.8;
  miner.behaviour = AgentBehaviour::Yielding;
  miner.side = AgentSide::Left;
  AgentSpec vehicle;
  vehicle.id = 4;
  vehicle.kind = AgentKind::Vehicle;
  vehicle.route = {{27.35, 28.05}, {41.65, 34.15}};
  vehicle.speed = 1.5;
  vehicle.start_time = 70;
  vehicle.behaviour = AgentBehaviour::Yielding;
  s.agents = {miner, vehicle};
  const AgentRun r = run_agents(map_named("demo"), s);
  EXPECT_EQ(r.metrics.status, RunStatus::Reached) << to_string(r.metrics.status);
  EXPECT_EQ(r.metrics.collisions_at_fault, 0);
}

TEST(Agents, AMinerWalkingIntoAStandingRobotIsNotItsFault) {
  // The robot's goal is where it stands (well, 0.35 m on): it barely moves; a non-reactive
  // miner walks through it.
  Scenario s;
  s.start = {10, 11.4, 0.0};
  s.goal = {10.4, 11.4};
  AgentSpec miner;
  miner.id = 3;
  miner.side = AgentSide::Centre;
  miner.speed = 1.0;
  miner.route = {{20, 11.2}, {5, 11.6}};
  miner.start_time = 2.0;
  s.agents = {miner};
  SimulationParams p;
  p.max_time = 25;
  p.fusion.goal_tolerance = 0.1;
  // Make it stand: no speed at all.
  p.robot.v_max = 0.01;
  p.robot.v_min = -0.01;
  p.robot.w_max = 0.01;
  const AgentRun r = run_agents(map_named("demo"), s, p);
  EXPECT_GE(r.metrics.collisions_not_at_fault, 1);
  EXPECT_EQ(r.metrics.collisions_at_fault, 0);
  ASSERT_FALSE(r.metrics.contacts.empty());
  EXPECT_GT(r.metrics.contacts[0].mover_speed, 0.5);
}

}  // namespace
}  // namespace drift
