#pragma once
// RoutePlanner: one global plan on a PlanningMap: A* on the inflated grid, the path in
// metres, and its metrics. Holds one AStar; use one planner per thread.
#include <vector>

#include "engine/global/astar.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/metrics/path_metrics.hpp"

namespace drift {

struct Route {
  SearchResult search;
  std::vector<Point2> path_m;  // cell centres of search.path [m]
  PathMetrics metrics;
};

class RoutePlanner {
 public:
  explicit RoutePlanner(const PlanningMap& map);

  Route plan(Cell start, Cell goal, const SearchParams& params, SearchObserver* observer = nullptr,
             const CancelToken* cancel = nullptr);
  // World coordinates [m]; a point outside the map gives StartOutsideMap / GoalOutsideMap.
  Route plan(Point2 start, Point2 goal, const SearchParams& params,
             SearchObserver* observer = nullptr, const CancelToken* cancel = nullptr);

 private:
  const PlanningMap* map_;
  AStar astar_;
};

}  // namespace drift
