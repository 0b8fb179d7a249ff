#pragma once
// The world a simulated robot moves in: the map with the run's static obstacles burnt in,
// its clearance field and the clearance rule on it, and the movers (scripted obstacles and
// agents). Obstacles and agents are validated here, their ids are unique across all of them,
// and they may be added, moved or removed between steps; agents reroute when the static
// world changes.
#include <vector>

#include "engine/agents/agent_router.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/nav/movers.hpp"
#include "engine/nav/scenario.hpp"
#include "engine/robot/footprint_checker.hpp"

namespace drift {

class ObstacleWorld {
 public:
  // The map alone; the map must outlive the world.
  ObstacleWorld(const PlanningMap& map, const Footprint& footprint);
  ObstacleWorld(const PlanningMap&&, const Footprint&) = delete;
  // The checker refers to this object's own grid and field: it is neither copied nor moved.
  ObstacleWorld(const ObstacleWorld&) = delete;
  ObstacleWorld& operator=(const ObstacleWorld&) = delete;

  // The scenario's obstacles and agents, at the start. Throws EngineError(InvalidArgument)
  // for a bad or off-map obstacle, a repeated id or an agent routed through rock, and
  // TooLarge for more than max_count of them.
  void populate(const Scenario& scenario, int max_count);

  const OccupancyGrid& grid() const { return grid_; }
  const FootprintChecker& checker() const { return checker_; }
  Movers& movers() { return movers_; }
  const Movers& movers() const { return movers_; }
  const std::vector<StaticObstacle>& statics() const { return statics_; }
  int statics_version() const { return statics_version_; }  // changes with the static obstacles
  // The router agents use on the world as it stands.
  AgentRouter router() const;

  // Between steps, at time t. These throw EngineError for bad input, a taken id, limits, or
  // (move, remove) an unknown id.
  void add_static(const StaticObstacle& o, double t);
  void add_moving(MovingObstacle o, double t);  // o.start is where it is at t; it moves from t
  void add_agent(const AgentSpec& a, double t); // it starts from its first route point at t
  void move(int id, Point2 position, double t);
  void remove(int id, double t);

 private:
  void check_new_id(int id) const;
  void rebuild();
  void statics_changed(double t);

  const PlanningMap* map_;
  int max_count_ = 0;
  std::vector<StaticObstacle> statics_;
  OccupancyGrid grid_;          // the map with the static obstacles burnt in
  DistanceField clearance_;
  FootprintChecker checker_;    // the clearance rule on grid_
  Movers movers_;
  int statics_version_ = 0;
};

}  // namespace drift
