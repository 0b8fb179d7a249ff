// The tracked chassis in scenes made for it: a crosscut too narrow for the paper's disc, a
// dead end to back out of, and every start the planner accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "engine/grid/ros_map_io.hpp"
#include "engine/nav/random_pairs.hpp"
#include "engine/nav/simulation.hpp"
#include "tests/support/geometry_check.hpp"
#include "tests/support/sanitizer_build.hpp"

namespace drift {
namespace {

// A map of rock with free boxes [x0, x1] x [y0, y1] in metres, at 0.1 m.
OccupancyGrid carve(double width, double height, std::initializer_list<std::array<double, 4>> boxes) {
  OccupancyGrid g(static_cast<int>(std::lround(width / 0.1)), static_cast<int>(std::lround(height / 0.1)), 0.1, {},
                  CellState::Occupied);
  for (const auto& b : boxes) {
    for (int y = static_cast<int>(std::lround(b[2] / 0.1)); y < static_cast<int>(std::lround(b[3] / 0.1)); ++y) {
      for (int x = static_cast<int>(std::lround(b[0] / 0.1)); x < static_cast<int>(std::lround(b[1] / 0.1)); ++x) {
        g.set({x, y}, CellState::Free);
      }
    }
  }
  return g;
}

// Two 4 m roadways joined only by a crosscut 1.0 m wide.
OccupancyGrid two_roadways_and_a_narrow_crosscut() {
  return carve(30, 20, {{1, 29, 2, 6}, {1, 29, 14, 18}, {14.5, 15.5, 6, 14}});
}

struct Drive {
  RunMetrics metrics;
  bool touched = false;
  double max_reverse = 0.0;  // the most negative speed driven [m/s]
  double max_turn = 0.0;     // the largest |w| at |v| < 0.05 m/s: turning on the spot [rad/s]
};

Drive drive(const PlanningMap& map, Pose2 start, Point2 goal, const SimulationParams& p) {
  Scenario s;
  s.start = start;
  s.goal = goal;
  Simulation sim(map, s, p);
  Drive d;
  while (!sim.done()) {
    const Frame f = sim.step();
    d.touched = d.touched || test::footprint_touches_grid(map.grid(), p.robot.footprint, f.pose);
    d.max_reverse = std::min(d.max_reverse, f.v);
    if (std::abs(f.v) < 0.05) d.max_turn = std::max(d.max_turn, std::abs(f.w));
  }
  d.metrics = sim.metrics();
  return d;
}

TEST(Chassis, TheRectanglePlansAndDrivesThroughACrosscutTooNarrowForTheDisc) {
  const OccupancyGrid grid = two_roadways_and_a_narrow_crosscut();
  const Pose2 start{4, 4, 0};
  const Point2 goal{26, 16};
  SimulationParams rect;
  const PlanningMap rect_map(grid, PlanningMapParams::for_robot(rect.robot));
  RoutePlanner rect_planner(rect_map);
  const Route r = rect_planner.plan(Point2{start.x, start.y}, goal, RouteOptions{});
  ASSERT_EQ(r.search.status, SearchStatus::Found);
  // It goes through the crosscut (the only way).
  bool in_crosscut = false;
  for (const Point2& q : r.path_m) in_crosscut = in_crosscut || (q.y > 8 && q.y < 12 && std::abs(q.x - 15.0) < 0.5);
  EXPECT_TRUE(in_crosscut);
  const Drive d = drive(rect_map, start, goal, rect);
  EXPECT_EQ(d.metrics.status, RunStatus::Reached) << to_string(d.metrics.status);
  EXPECT_FALSE(d.touched);
  std::printf("[ numbers  ] narrow crosscut, 1.0 x 0.6 m rectangle: %s in %.1f s, least gap %.3f m\n",
              to_string(d.metrics.status), d.metrics.time_s, d.metrics.min_obstacle_distance_m);

  SimulationParams disc;
  disc.robot.footprint = Footprint::circle(0.6);
  const PlanningMap disc_map(grid, PlanningMapParams::for_robot(disc.robot));
  RoutePlanner disc_planner(disc_map);
  EXPECT_EQ(disc_planner.plan(Point2{start.x, start.y}, goal, RouteOptions{}).search.status, SearchStatus::NoPath);
}

TEST(Chassis, BacksOrTurnsOutOfADeadEndWithTheGoalBehind) {
  // A 2.5 m-wide dead end off a roadway; the robot faces its end wall from 1.5 m away.
  const OccupancyGrid grid = carve(30, 12, {{1, 20, 4, 8}, {20, 27, 4.75, 7.25}});
  SimulationParams p;
  const PlanningMap map(grid, PlanningMapParams::for_robot(p.robot));
  const Pose2 start{27 - 1.5 - 0.5, 6.0, 0.0};  // its front 1.5 m from the end wall
  const Point2 goal{4, 6};
  RoutePlanner planner(map);
  const Route r = planner.plan(start, goal, RouteOptions{});
  ASSERT_EQ(r.search.status, SearchStatus::Found);
  EXPECT_NE(r.start_manoeuvre.manoeuvre, StartManoeuvre::None);  // it says the start needs one
  const Drive d = drive(map, start, goal, p);
  EXPECT_EQ(d.metrics.status, RunStatus::Reached) << to_string(d.metrics.status);
  EXPECT_FALSE(d.touched);
  EXPECT_TRUE(d.max_reverse < -0.05 || d.max_turn > 0.3) << "reversed " << d.max_reverse << " turned " << d.max_turn;
  std::printf("[ numbers  ] dead end: %s in %.1f s (start manoeuvre %s), fastest reverse %.2f m/s, "
              "fastest turn on the spot %.2f rad/s\n",
              to_string(d.metrics.status), d.metrics.time_s, to_string(r.start_manoeuvre.manoeuvre), d.max_reverse,
              d.max_turn);
}

TEST(Chassis, NoRoomToTurnMeansReversing) {
  // The same dead end 1.0 m wide: the chassis cannot turn in it and must back out.
  const OccupancyGrid grid = carve(30, 12, {{1, 20, 4, 8}, {20, 27, 5.5, 6.5}});
  SimulationParams p;
  const PlanningMap map(grid, PlanningMapParams::for_robot(p.robot));
  const Pose2 start{25.0, 6.0, 0.0};
  RoutePlanner planner(map);
  const Route r = planner.plan(start, {4, 6}, RouteOptions{});
  ASSERT_EQ(r.search.status, SearchStatus::Found);
  EXPECT_EQ(r.start_manoeuvre.manoeuvre, StartManoeuvre::Reverse);
  const Drive d = drive(map, start, {4, 6}, p);
  EXPECT_EQ(d.metrics.status, RunStatus::Reached) << to_string(d.metrics.status);
  EXPECT_FALSE(d.touched);
  EXPECT_LT(d.max_reverse, -0.05);
}

// The regression of the tracked-chassis issue: a start the planner accepts always lets the
// robot drive away (before, the DWA asked for more clearance than the planner, braked,
// replanned from the same pose and ended blocked without moving).
class AcceptedStarts : public ::testing::TestWithParam<const char*> {};

TEST_P(AcceptedStarts, TheRobotAlwaysDrivesAway) {
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + GetParam() + ".yaml"), {});
  SimulationParams p;
  // The slowest of these 80 starts has driven 0.5 m after 9.3 s (most after 4-5 s).
  p.max_time = 12.0;
  RoutePlanner planner(map);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const OccupancyGrid& g = map.grid();
  const auto goals = random_pairs(map, 200, 11);
  int tried = 0, near_walls = 0;
  const int starts = test::samples(40);  // 40 in release
  for (int attempt = 0; attempt < 200000 && tried < starts; ++attempt) {
    // Any pose near a wall, at any heading, that the planner accepts.
    const Cell c{static_cast<int>(rng() % g.width()), static_cast<int>(rng() % g.height())};
    if (!g.is_free(c) || map.clearance().at(c) > 0.9) continue;
    const Point2 at = g.centre_of(c);
    const Pose2 start{at.x + (u(rng) - 0.5) * 0.1, at.y + (u(rng) - 0.5) * 0.1, (2 * u(rng) - 1) * M_PI};
    const Point2 goal = g.centre_of(goals[tried % goals.size()].second);
    if (planner.plan(start, goal, RouteOptions{}).search.status != SearchStatus::Found) continue;
    ++tried;
    near_walls += map.checker().gap(start, 1.0) < 0.3;
    Scenario s;
    s.start = start;
    s.goal = goal;
    Simulation sim(map, s, p);
    while (!sim.done()) sim.step();
    const RunMetrics m = sim.metrics();
    EXPECT_GT(m.distance_m, 0.5) << GetParam() << " start " << start.x << ", " << start.y << ", " << start.theta
                                 << ": " << to_string(m.status);
    EXPECT_NE(m.status, RunStatus::Collided) << m.collided_with;
  }
  EXPECT_EQ(tried, starts);
  EXPECT_GT(near_walls, starts / 4);
}

INSTANTIATE_TEST_SUITE_P(BundledMaps, AcceptedStarts, ::testing::Values("demo", "mine_a"));

TEST(Chassis, GroundThatSlipsMoreThanModelledStillArrives) {
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/demo.yaml"), {});
  SimulationParams slippery;
  slippery.robot.plant_slip = 2.2;  // the controller still believes 1.5
  Scenario s;
  s.start = {4, 11.5, 0};
  s.goal = {76, 31.5};
  Simulation sim(map, s, slippery);
  while (!sim.done()) sim.step();
  EXPECT_EQ(sim.metrics().status, RunStatus::Reached);
  SimulationParams exact;
  Simulation same(map, s, exact);
  while (!same.done()) same.step();
  // Slip shows in the tracking: the robot strays further from the route.
  EXPECT_GT(sim.metrics().max_deviation_m, same.metrics().max_deviation_m);
}

}  // namespace
}  // namespace drift
