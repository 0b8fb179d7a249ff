#pragma once
// RoutePlanner: one global plan on a PlanningMap: A* on the cells where the footprint fits,
// stepping only where it fits facing the step (paper 2.1-2.3), then the adaptive B-spline
// smoothing (paper 2.4) checked with the oriented footprint, with the metrics of both.
// Holds one AStar; use one planner per thread.
#include <vector>

#include "engine/global/astar.hpp"
#include "engine/global/corridor_search.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/metrics/path_metrics.hpp"
#include "engine/metrics/path_shape.hpp"
#include "engine/nav/start_manoeuvre.hpp"
#include "engine/smooth/adaptive_smoother.hpp"

namespace drift {

struct RouteOptions {
  SearchParams search = improved_search_params();
  SmoothingParams smoothing;  // Auto by default; mode Off skips it
  // Hierarchical routing (corridor_search.hpp) on this planner's map when set; the full
  // search when null.
  const CorridorSearch* corridor = nullptr;
  CorridorParams corridor_params;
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
  bool has_start_heading = false;
  StartManoeuvreReport start_manoeuvre;  // when the start came with a heading and a path was found
  bool hierarchical = false;             // the options asked for the corridor
  CorridorRoute corridor;                // then: the roadways used, widenings, whether it fell back
};

class RoutePlanner {
 public:
  explicit RoutePlanner(const PlanningMap& map);
  RoutePlanner(const PlanningMap&&) = delete;
  const PlanningMap& map() const { return *map_; }

  Route plan(Cell start, Cell goal, const RouteOptions& options, RouteObservers observers = {},
             const CancelToken* cancel = nullptr);
  // World coordinates [m]; a point outside the map gives StartOutsideMap / GoalOutsideMap.
  Route plan(Point2 start, Point2 goal, const RouteOptions& options, RouteObservers observers = {},
             const CancelToken* cancel = nullptr);
  // From a start pose: StartBlocked unless the footprint fits there at its heading (the
  // clearance rule with the map's margin); the route says what manoeuvre the start needs.
  Route plan(Pose2 start, Point2 goal, const RouteOptions& options, RouteObservers observers = {},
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
