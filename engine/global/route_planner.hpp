#pragma once
// RoutePlanner: one global plan on a PlanningMap: A* on the inflated grid (paper 2.1-2.3),
// then the adaptive B-spline smoothing (paper 2.4), with the metrics of both. Holds one
// AStar; use one planner per thread.
#include <vector>

#include "engine/global/astar.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/metrics/path_metrics.hpp"
#include "engine/metrics/path_shape.hpp"
#include "engine/smooth/adaptive_smoother.hpp"

namespace drift {

struct RouteOptions {
  SearchParams search = improved_search_params();
  SmoothingParams smoothing;  // Auto by default; mode Off skips it
};

struct RouteObservers {
  SearchObserver* search = nullptr;
  SmoothingObserver* smoothing = nullptr;
};

struct Route {
  SearchResult search;
  std::vector<Point2> path_m;  // cell centres of search.path [m]
  PathMetrics metrics;         // of the cell path
  SmoothedPath smoothed;       // empty unless the search found a path and smoothing ran
  PathShape raw_shape;         // of path_m
  PathShape smoothed_shape;    // of smoothed.points
};

class RoutePlanner {
 public:
  explicit RoutePlanner(const PlanningMap& map);
  const PlanningMap& map() const { return *map_; }

  Route plan(Cell start, Cell goal, const RouteOptions& options, RouteObservers observers = {},
             const CancelToken* cancel = nullptr);
  // World coordinates [m]; a point outside the map gives StartOutsideMap / GoalOutsideMap.
  Route plan(Point2 start, Point2 goal, const RouteOptions& options, RouteObservers observers = {},
             const CancelToken* cancel = nullptr);
  // The search alone, no smoothing.
  Route plan(Cell start, Cell goal, const SearchParams& search);
  Route plan(Point2 start, Point2 goal, const SearchParams& search);

 private:
  const PlanningMap* map_;
  AStar astar_;
  AdaptiveSmoother smoother_;
};

}  // namespace drift
