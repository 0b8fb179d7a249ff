#pragma once
// The DWA comparison: seeded scenarios on random routes of 40-70 m (an ore heap, a miner
// head-on and a vehicle at a junction, agents that keep to the roadways), each run with the
// classic DWA, the improved DWA with movers frozen where seen, and the improved DWA with
// their motion predicted from sensing (and, for comparison, from an oracle), on the same
// global route and obstacles; with non-reactive agents (the worst case) and yielding ones;
// with the tracked chassis (a 1.0 m x 0.6 m rectangle) and with the paper's disc (0.6 m).
#include <cstdint>
#include <vector>

#include "experiments/experiment_types.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/nav/scenario.hpp"

namespace drift::experiments {

inline constexpr double kDwaMinPair = 40.0, kDwaMaxPair = 70.0;  // straight line [m]
inline constexpr double kDwaMaxRoute = 90.0;                     // route length [m]

struct DwaScenario {
  int index = 0;
  Scenario scenario;           // non-reactive agents
  Scenario yielding;           // the same, with yielding agents
  std::vector<Point2> route;  // the improved global route all three controllers follow
};

// The improved route from a to b, or empty when there is none or it is longer than
// kDwaMaxRoute (the scenario is then skipped).
std::vector<Point2> dwa_candidate_route(RoutePlanner& planner, Cell a, Cell b);
DwaScenario make_dwa_scenario(const PlanningMap& map, int index, Cell a, Cell b, std::vector<Point2> route,
                              std::uint64_t seed);

// The runs of one scenario: with non-reactive agents each controller with the rectangle and
// the disc (disc_map is planned for the disc) and the improved one with an oracle; with
// yielding agents each controller with the rectangle. traces (when given) gets each
// non-reactive rectangle run's frames.
std::vector<DwaRow> dwa_rows(const PlanningMap& map, const PlanningMap& disc_map, const std::string& map_name,
                             const DwaScenario& s, std::vector<DwaTrace>* traces);

}  // namespace drift::experiments
