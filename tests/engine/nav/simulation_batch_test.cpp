// Issue 5's comparison on seeded scenarios: classic DWA, improved DWA with frozen moving
// obstacles and improved DWA with prediction, on the same routes and obstacles.
#include <gtest/gtest.h>

#include <cstdio>

#include "engine/grid/ros_map_io.hpp"
#include "engine/nav/scenario_generator.hpp"
#include "engine/nav/simulation.hpp"
#include "engine/nav/random_pairs.hpp"

namespace drift {
namespace {

struct Tally {
  int runs = 0, reached = 0, collisions = 0, moving_collisions = 0;
  double time = 0, deviation = 0, w_std = 0, w_variation = 0;
};

class ControllerComparison : public ::testing::TestWithParam<const char*> {};

TEST_P(ControllerComparison, ImprovedDeviatesLessAndPredictionCutsCollisions) {
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + GetParam() + ".yaml"), {});
  SimulationParams improved;
  SimulationParams frozen;
  frozen.dwa.predict_moving = false;
  SimulationParams classic;
  classic.dwa = DwaParams::classic();
  const SimulationParams* variants[3] = {&classic, &frozen, &improved};
  Tally tally[3];
  int scenarios = 0;
  std::uint64_t seed = 1;
  RoutePlanner planner(map);
  for (const auto& [a, b] : random_pairs(map, 400, 99, 40.0, 70.0)) {
    if (scenarios == 50) break;
    Scenario s;
    s.start = {map.grid().centre_of(a).x, map.grid().centre_of(a).y, 0.0};
    s.goal = map.grid().centre_of(b);
    const std::vector<Point2> route = Simulation::plan_global_route(planner, s, improved);
    if (route.empty() || route_length(route) > 90.0) continue;
    const Scenario obstacles = random_obstacle_scenario(map, route, seed++);
    s.statics = obstacles.statics;
    s.moving = obstacles.moving;
    s.start.theta = heading_along(route, 0.5);
    ++scenarios;
    for (int v = 0; v < 3; ++v) {
      Simulation sim(map, s, *variants[v], route);
      while (!sim.done()) sim.step();
      const RunMetrics m = sim.metrics();
      Tally& t = tally[v];
      ++t.runs;
      t.reached += m.status == RunStatus::Reached;
      t.collisions += m.status == RunStatus::Collided;
      t.moving_collisions += m.status == RunStatus::Collided && m.collided_with == "moving";
      t.time += m.status == RunStatus::Reached ? m.time_to_goal_s : 0.0;
      t.deviation += m.mean_deviation_m;
      t.w_std += m.w_std;
      t.w_variation += m.w_variation;
    }
  }
  ASSERT_EQ(scenarios, 50);
  const char* names[3] = {"classic", "improved, frozen", "improved, predicted"};
  for (int v = 0; v < 3; ++v) {
    const Tally& t = tally[v];
    std::printf("[ numbers  ] %s %-20s reached %d/%d, collisions %d (moving %d), mean time to goal %.1f s, "
                "mean deviation %.3f m, w std %.3f rad/s, sum |dw| %.2f rad/s\n",
                GetParam(), names[v], t.reached, t.runs, t.collisions, t.moving_collisions,
                t.reached ? t.time / t.reached : 0.0, t.deviation / t.runs, t.w_std / t.runs, t.w_variation / t.runs);
  }
  EXPECT_LT(tally[2].deviation, tally[0].deviation);
  EXPECT_LE(tally[2].collisions, tally[0].collisions);
  EXPECT_LT(tally[2].moving_collisions, tally[1].moving_collisions);
}

// One large map: 150 runs (90 s). The experiments run this comparison with agents that keep to
// the roadways on all three maps (docs/experiments).
INSTANTIATE_TEST_SUITE_P(LargeMaps, ControllerComparison, ::testing::Values("mine_b"));

}  // namespace
}  // namespace drift
