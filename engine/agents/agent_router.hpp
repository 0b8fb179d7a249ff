#pragma once
// AgentRouter: the paths agents follow. Between consecutive waypoints an A* on the cells
// where the agent's half width fits (with the width penalty in g, so it follows the
// roadway's centre, never rock or a static obstacle), searched in a window around the leg
// that grows until the leg is found; then the path is shifted to the agent's side of the
// roadway, as far as the room there allows.
#include <vector>

#include "engine/agents/agent.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

class AgentRouter {
 public:
  // The world (with static obstacles burnt in), its DistanceField and the width penalty of
  // its cells (width_penalty.hpp), or null for none; all must outlive the router.
  AgentRouter(const OccupancyGrid& world, const DistanceField& clearance, const TiledField<std::uint16_t>* penalty);
  AgentRouter(const OccupancyGrid&&, const DistanceField&, const TiledField<std::uint16_t>*) = delete;
  AgentRouter(const OccupancyGrid&, const DistanceField&&, const TiledField<std::uint16_t>*) = delete;

  // The path [m] from the agent's first route point through every other, or throws
  // EngineError(InvalidArgument) naming the agent (index) and the point it cannot reach.
  std::vector<Point2> route(const AgentSpec& agent, int index) const;
  // Whether the agent fits at p: on a free cell whose clearance holds its half width (the
  // one rule for where an agent may stand, for routes, sides and the scenario generator).
  bool fits(const AgentSpec& agent, Point2 p) const;

 private:
  std::vector<Point2> leg(Point2 from, Point2 to, double half_width, bool& found) const;
  std::vector<Point2> to_side(std::vector<Point2> path, const AgentSpec& agent) const;
  std::vector<Point2> smoothed(std::vector<Point2> path, const AgentSpec& agent) const;
  const OccupancyGrid* world_;
  const DistanceField* clearance_;
  const TiledField<std::uint16_t>* penalty_;
};

}  // namespace drift
