#include "engine/nav/run_route.hpp"

#include <cmath>

namespace drift {

std::vector<Point2> plan_run_route(RoutePlanner& planner, Point2 from, Point2 to, const SimulationParams& p) {
  RouteOptions options;
  options.search = p.search;
  options.smoothing = p.smoothing;
  // A robot stopped close to an obstacle may stand on a cell the footprint does not fit:
  // start from the nearest open cell within a metre.
  const OccupancyGrid& t = planner.map().traversable();
  Cell start = t.cell_towards(from);
  if (!t.is_free(start)) {
    const int reach = static_cast<int>(std::ceil(1.0 / t.resolution()));
    double best = 1e18;
    const Cell c = start;
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (t.is_free(n) && dx * dx + dy * dy < best) {
          best = dx * dx + dy * dy;
          start = n;
        }
      }
    }
  }
  const Route r = planner.plan(start, t.cell_at(to).value_or(Cell{-1, -1}), options);
  if (r.search.status != SearchStatus::Found) return {};
  std::vector<Point2> path = r.smoothed.points.empty() ? r.path_m : r.smoothed.points;
  path.front() = from;
  return path;
}

}  // namespace drift
