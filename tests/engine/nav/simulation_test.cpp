#include "engine/nav/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "engine/core/engine_error.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/nav/scenario_generator.hpp"
#include "tests/support/geometry_check.hpp"

namespace drift {
namespace {

const PlanningMap& demo_map() {
  static const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/demo.yaml"), {});
  return map;
}

Scenario demo_route() {
  Scenario s;
  s.start = {4, 11.5, 0};
  s.goal = {76, 31.5};
  return s;
}

struct Outcome {
  std::vector<Frame> frames;
  RunMetrics metrics;
  // Recomputed from the frames with the tests' own geometry: did the footprint ever touch
  // the map or a static obstacle, how near did it come to a moving one (gap, and centre to
  // centre).
  bool touched = false;
  double min_gap = 1e9;
  double closest_mover = 1e9;
};

Outcome run(const PlanningMap& map, const Scenario& s, const SimulationParams& p = {}) {
  Simulation sim(map, s, p);
  Outcome out;
  OccupancyGrid world = map.grid();
  for (const StaticObstacle& o : s.statics) burn_into(world, o);
  while (!sim.done()) out.frames.push_back(sim.step());
  out.metrics = sim.metrics();
  for (const Frame& f : out.frames) {
    out.touched = out.touched || test::footprint_touches_grid(world, p.robot.footprint, f.pose);
    for (const ObstacleState& o : f.moving) {
      out.min_gap = std::min(out.min_gap, test::footprint_disc_gap(p.robot.footprint, f.pose, o.position, o.radius));
      out.closest_mover = std::min(out.closest_mover, std::hypot(o.position.x - f.pose.x, o.position.y - f.pose.y));
    }
  }
  return out;
}

// Clear of everything: no contact with the world, a positive gap to every moving obstacle.
void expect_clear(const Outcome& o) {
  EXPECT_FALSE(o.touched);
  EXPECT_GT(o.min_gap, 0.0);
}

TEST(Simulation, FreeRunReachesTheGoal) {
  const Outcome o = run(demo_map(), demo_route());
  EXPECT_EQ(o.metrics.status, RunStatus::Reached);
  expect_clear(o);
  const Frame& last = o.frames.back();
  EXPECT_LT(std::hypot(last.pose.x - 76, last.pose.y - 31.5), 0.31);
  EXPECT_GT(o.metrics.mean_speed, 0.5);
}

TEST(Simulation, StaticObstacleHalfAcrossTheRoadway) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  s.statics.push_back(ore_half_across(demo_map(), route, 25.0, 1));
  const Outcome o = run(demo_map(), s);
  EXPECT_EQ(o.metrics.status, RunStatus::Reached) << o.metrics.collided_with;
  expect_clear(o);
  bool saw_block = false;
  for (const Frame& f : o.frames) saw_block = saw_block || f.path_blocked;
  EXPECT_TRUE(saw_block);
}

TEST(Simulation, PersonWalkingHeadOn) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  s.moving.push_back(walker_head_on(demo_map(), route, 40.0, 0.7, 1));
  const Outcome o = run(demo_map(), s);
  EXPECT_EQ(o.metrics.status, RunStatus::Reached) << o.metrics.collided_with;
  expect_clear(o);
  EXPECT_LT(o.closest_mover, 3.0);  // they did meet
}

TEST(Simulation, VehicleCrossingAtAJunction) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  const double len = route_length(route);
  s.moving.push_back(vehicle_crossing(route, widest_point(demo_map(), route, 0.2 * len, 0.8 * len), 0.85, 1));
  const Outcome o = run(demo_map(), s);
  EXPECT_EQ(o.metrics.status, RunStatus::Reached) << o.metrics.collided_with;
  expect_clear(o);
  // They did meet: centre to centre, with the 4 m vehicle's half length and the room the
  // prediction leaves people and vehicles.
  EXPECT_LT(o.closest_mover, 6.0);
}

TEST(Simulation, TwoMovingObstaclesAtOnce) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  const double len = route_length(route);
  s.moving.push_back(walker_head_on(demo_map(), route, 35.0, 0.6, 1));
  s.moving.push_back(vehicle_crossing(route, widest_point(demo_map(), route, 0.4 * len, 0.8 * len), 0.85, 2));
  const Outcome o = run(demo_map(), s);
  EXPECT_EQ(o.metrics.status, RunStatus::Reached) << o.metrics.collided_with;
  // The scripted vehicle goes through anything, the robot too: where it is standing when the
  // vehicle comes, that is not the robot's fault; it never touches the world, and never
  // drives into a mover.
  EXPECT_FALSE(o.touched);
  EXPECT_EQ(o.metrics.collisions_at_fault, 0);
  EXPECT_LE(o.metrics.collisions_not_at_fault, 1);
  EXPECT_LT(o.closest_mover, 4.0);
}

TEST(Simulation, FullyBlockedRoadwayEndsAsTheMapWithTheWallAllows) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  s.statics.push_back(wall_across(demo_map(), route, 20.0, 1));
  // Whether a way round exists, asked of the planner on the map with the wall in it.
  OccupancyGrid walled = demo_map().grid();
  burn_into(walled, s.statics[0]);
  const PlanningMap with_wall(std::move(walled), demo_map().params());
  const bool way_round = !Simulation::plan_global_route(with_wall, s, {}).empty();
  const Outcome o = run(demo_map(), s);
  EXPECT_EQ(o.metrics.status, way_round ? RunStatus::Reached : RunStatus::Blocked) << to_string(o.metrics.status);
  EXPECT_FALSE(o.touched);
  EXPECT_GE(o.metrics.replans, 1);
  std::printf("[ numbers  ] blocked roadway: %s after %d replans, %.1f s\n", to_string(o.metrics.status),
              o.metrics.replans, o.metrics.time_s);
}

TEST(Simulation, BlockedRoadwayWithALoopAroundIsRerouted) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  // On the upper main roadway, between the two crosscuts: the lower one leads round.
  s.statics.push_back(wall_across(demo_map(), route, 50.0, 1));
  const Outcome o = run(demo_map(), s);
  EXPECT_EQ(o.metrics.status, RunStatus::Reached) << to_string(o.metrics.status);
  EXPECT_GE(o.metrics.replans, 1);
  EXPECT_FALSE(o.touched);
  std::printf("[ numbers  ] rerouted: %d replans, %.1f s, %.1f m driven\n", o.metrics.replans, o.metrics.time_s,
              o.metrics.distance_m);
}

TEST(Simulation, NoRouteAtAllEndsBlocked) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  // Walls across the route near both ends leave the robot boxed in.
  s.statics.push_back(wall_across(demo_map(), route, 3.0, 1));
  s.statics.push_back(wall_across(demo_map(), route, route_length(route) - 3.0, 2));
  const Outcome o = run(demo_map(), s);
  EXPECT_EQ(o.metrics.status, RunStatus::Blocked);
  EXPECT_FALSE(o.touched);
}

TEST(Simulation, AMoverClosingTheWayIsWaitedForPastTheLastReplan) {
  // A mover stands across the roadway 4 m before the goal, where there is no way round, for
  // five minutes, then goes (through the rock, as scripted movers do). The robot waits for
  // it (10 s here), then its replans fail for it and run out; that is not a closure of the way by
  // the static world, so the robot waits on, and arrives once it has gone.
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  MovingObstacle m;
  m.id = 1;
  m.start = point_along(route, route_length(route) - 4.0);
  m.radius = 3.0;
  m.velocity = {0.0, 2.0};
  m.start_time = 300.0;
  s.moving.push_back(m);
  StaticObstacle as_static;
  as_static.centre = m.start;
  as_static.radius = m.radius;
  OccupancyGrid closed = demo_map().grid();
  burn_into(closed, as_static);
  ASSERT_TRUE(Simulation::plan_global_route(PlanningMap(std::move(closed), demo_map().params()), s, {}).empty());
  SimulationParams p;
  p.fusion.max_wait = 10.0;  // stuck, and replanning, sooner: the replans run out well before it goes
  const Outcome o = run(demo_map(), s, p);
  std::printf("[ numbers  ] waited past the replans: %s, %d replans, %.1f s waited, at the goal at %.1f s\n",
              to_string(o.metrics.status), o.metrics.replans, o.metrics.waited_s, o.metrics.time_to_goal_s);
  EXPECT_EQ(o.metrics.status, RunStatus::Reached) << to_string(o.metrics.status);
  EXPECT_GE(o.metrics.replans, p.fusion.max_replans);
  EXPECT_GT(o.metrics.time_to_goal_s, m.start_time);
  EXPECT_FALSE(o.touched);
  EXPECT_EQ(o.metrics.collisions_at_fault, 0);
}

TEST(Simulation, SameInputsGiveIdenticalFrames) {
  Scenario s = demo_route();
  const auto route = Simulation::plan_global_route(demo_map(), s, {});
  s.moving.push_back(walker_head_on(demo_map(), route, 30.0, 0.7, 1));
  const Outcome a = run(demo_map(), s), b = run(demo_map(), s);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  // Every number of every frame, bit for bit: the pose, the command, the chosen trajectory,
  // the candidates, the obstacles and the sub-goal.
  auto numbers = [](const Frame& f) {
    std::vector<double> v{f.t, f.pose.x, f.pose.y, f.pose.theta, f.v, f.w, f.sub_goal.x, f.sub_goal.y, f.min_gap,
                          static_cast<double>(f.sub_goal_index), static_cast<double>(f.status)};
    for (const Point2& p : f.chosen.points) v.insert(v.end(), {p.x, p.y});
    for (const Trajectory& t : f.candidates) {
      v.insert(v.end(), {t.v, t.w, t.cost});
      for (const Point2& p : t.points) v.insert(v.end(), {p.x, p.y});
    }
    for (const ObstacleState& o : f.moving) v.insert(v.end(), {o.position.x, o.position.y, o.radius});
    return v;
  };
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const auto x = numbers(a.frames[i]), y = numbers(b.frames[i]);
    ASSERT_EQ(x.size(), y.size()) << "frame " << i;
    ASSERT_EQ(0, std::memcmp(x.data(), y.data(), x.size() * sizeof(double))) << "frame " << i;
  }
}

TEST(Simulation, ObstacleAddedMidRunShowsUpInTheNextFrames) {
  Scenario s = demo_route();
  Simulation sim(demo_map(), s, {});
  for (int i = 0; i < 20; ++i) sim.step();
  MovingObstacle m;
  m.id = 9;
  m.start = {20, 12};
  m.velocity = {-0.5, 0};
  sim.add_moving_obstacle(m);
  const Frame f = sim.step();
  ASSERT_EQ(f.moving.size(), 1u);
  EXPECT_EQ(f.moving[0].id, 9);
  EXPECT_NEAR(f.moving[0].position.x, 20.0 - 0.5 * 0.1, 1e-9);
  EXPECT_THROW(sim.add_moving_obstacle(m), EngineError);  // the id is taken
  sim.remove_obstacle(9);
  EXPECT_TRUE(sim.step().moving.empty());
  EXPECT_THROW(sim.remove_obstacle(9), EngineError);
}

TEST(Simulation, BadInputIsAClearError) {
  Scenario wall = demo_route();
  wall.start = {1, 1, 0};
  EXPECT_THROW(Simulation(demo_map(), wall, {}), EngineError);
  Scenario outside = demo_route();
  outside.goal = {500, 500};
  EXPECT_THROW(Simulation(demo_map(), outside, {}), EngineError);
  Scenario nan_obstacle = demo_route();
  MovingObstacle m;
  m.start = {std::nan(""), 3};
  nan_obstacle.moving.push_back(m);
  EXPECT_THROW(Simulation(demo_map(), nan_obstacle, {}), EngineError);
  Scenario off_map = demo_route();
  StaticObstacle far;
  far.id = 5;
  far.centre = {500, 500};
  far.radius = 1;
  off_map.statics.push_back(far);
  EXPECT_THROW(Simulation(demo_map(), off_map, {}), EngineError);
  SimulationParams p;
  p.robot.dt = -0.1;
  EXPECT_THROW(Simulation(demo_map(), demo_route(), p), EngineError);
  p = {};
  p.dwa.horizon = 0.01;
  EXPECT_THROW(Simulation(demo_map(), demo_route(), p), EngineError);
  p = {};
  p.max_obstacles = 1;
  Scenario many = demo_route();
  many.moving.resize(2);
  many.moving[0].id = 1;
  many.moving[0].start = {10, 10};
  many.moving[1].id = 2;
  many.moving[1].start = {12, 10};
  EXPECT_THROW(Simulation(demo_map(), many, p), EngineError);
}

}  // namespace
}  // namespace drift
