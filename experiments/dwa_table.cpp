#include "experiments/dwa_table.hpp"

#include <algorithm>

#include "engine/core/polyline.hpp"
#include "engine/nav/scenario_generator.hpp"
#include "engine/nav/simulation.hpp"

namespace drift::experiments {

namespace {

struct Controller {
  const char* id;
  SimulationParams params;
};

std::vector<Controller> controllers() {
  Controller classic{"classic", {}};
  classic.params.dwa = DwaParams::classic();
  Controller frozen{"improved_frozen", {}};
  frozen.params.dwa.predict_moving = false;
  Controller improved{"improved", {}};
  return {classic, frozen, improved};
}

// One run of the table: a controller, the agents' behaviour, the footprint.
struct Run {
  Controller controller;
  bool yielding = false;
  bool disc = false;
};

std::vector<Run> runs() {
  std::vector<Run> out;
  for (const bool disc : {false, true})
    for (const Controller& c : controllers()) out.push_back({c, false, disc});
  Controller oracle{"improved_oracle", {}};
  oracle.params.prediction = PredictionSource::Oracle;
  out.push_back({oracle, false, false});
  for (const Controller& c : controllers()) out.push_back({c, true, false});
  return out;
}

// The BARN challenge's score of a run: success x (L / v_max) / clip(T, 2 L / v_max, 8 L / v_max).
double barn_score(bool reached, double route_m, double time_s, double v_max) {
  if (!reached || route_m <= 0.0) return 0.0;
  const double ideal = route_m / v_max;
  return ideal / std::clamp(time_s, 2.0 * ideal, 8.0 * ideal);
}

Scenario endpoints(const PlanningMap& map, Cell a, Cell b) {
  Scenario s;
  const Point2 start = map.grid().centre_of(a);
  s.start = {start.x, start.y, 0.0};
  s.goal = map.grid().centre_of(b);
  return s;
}

}  // namespace

std::vector<Point2> dwa_candidate_route(RoutePlanner& planner, Cell a, Cell b) {
  std::vector<Point2> route =
      Simulation::plan_global_route(planner, endpoints(planner.map(), a, b), SimulationParams{});
  if (route.empty() || route_length(route) > kDwaMaxRoute) return {};
  return route;
}

DwaScenario make_dwa_scenario(const PlanningMap& map, int index, Cell a, Cell b, std::vector<Point2> route,
                              std::uint64_t seed) {
  DwaScenario d;
  d.index = index;
  d.scenario = endpoints(map, a, b);
  const Scenario obstacles = random_agent_scenario(map, route, seed, AgentBehaviour::NonReactive);
  d.scenario.statics = obstacles.statics;
  d.scenario.agents = obstacles.agents;
  d.scenario.start.theta = heading_along(route, 0.5);
  d.yielding = d.scenario;
  for (AgentSpec& a : d.yielding.agents) a.behaviour = AgentBehaviour::Yielding;
  d.route = std::move(route);
  return d;
}

std::vector<DwaRow> dwa_rows(const PlanningMap& map, const PlanningMap& disc_map, const std::string& map_name,
                             const DwaScenario& s, std::vector<DwaTrace>* traces) {
  std::vector<DwaRow> rows;
  double survivability = -1.0;
  for (Run run : runs()) {
    Controller& c = run.controller;
    if (run.disc) c.params.robot.footprint = disc_map.params().footprint;
    // The disc may not fit at the start or the goal: the run is then not made, and the row says so.
    const PlanningMap& planned = run.disc ? disc_map : map;
    const Scenario& scenario = run.yielding ? s.yielding : s.scenario;
    DwaRow row;
    row.map = map_name;
    row.scenario = s.index;
    row.controller = c.id;
    row.footprint = run.disc ? "disc" : "rectangle";
    row.agents = run.yielding ? "yielding" : "non_reactive";
    row.route_length_m = route_length(s.route);
    if (!planned.checker().fits(scenario.start, c.params.robot.margin) ||
        !planned.checker().fits_some_heading(scenario.goal, c.params.robot.margin)) {
      row.status = "not_run";
      rows.push_back(row);
      continue;
    }
    Simulation sim(planned, scenario, c.params, s.route);
    // A robot standing at the start, against the non-reactive agents: the scenario's own difficulty.
    if (survivability < 0.0 && !run.yielding && !run.disc) survivability = sim.survivability();
    row.survivability_s = survivability;
    DwaTrace trace;
    trace.controller = c.id;
    const bool traced = traces && !run.disc && !run.yielding && c.params.prediction == PredictionSource::Sensing;
    while (!sim.done()) {
      const Frame f = sim.step();
      if (!traced) continue;
      trace.t.push_back(f.t);
      trace.v.push_back(f.v);
      trace.w.push_back(f.w);
      trace.gap.push_back(f.min_gap);
      trace.trail.push_back({f.pose.x, f.pose.y});
      trace.agent_trails.resize(std::max(trace.agent_trails.size(), f.agents.size()));
      for (std::size_t i = 0; i < f.agents.size(); ++i) trace.agent_trails[i].push_back({f.agents[i].pose.x, f.agents[i].pose.y});
    }
    const RunMetrics m = sim.metrics();
    row.status = to_string(m.status);
    row.collided_with = m.collided_with;
    row.time_to_goal_s = m.time_to_goal_s;
    row.mean_deviation_m = m.mean_deviation_m;
    row.max_deviation_m = m.max_deviation_m;
    row.w_std = m.w_std;
    row.w_variation = m.w_variation;
    row.min_obstacle_distance_m = m.min_obstacle_distance_m;
    row.replans = m.replans;
    row.distance_m = m.distance_m;
    row.at_fault = m.collisions_at_fault;
    row.not_at_fault = m.collisions_not_at_fault;
    row.waited_s = m.waited_s;
    row.barn_score = barn_score(m.status == RunStatus::Reached, row.route_length_m, m.time_to_goal_s, c.params.robot.v_max);
    rows.push_back(row);
    if (traced) traces->push_back(std::move(trace));
  }
  return rows;
}

}  // namespace drift::experiments
