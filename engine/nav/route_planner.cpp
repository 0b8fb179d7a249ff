#include "engine/nav/route_planner.hpp"

#include <limits>

namespace drift {

namespace {

// A cell guaranteed to be outside any grid, for points outside the map or non-finite.
constexpr Cell kOutside{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};

Cell cell_or_outside(const OccupancyGrid& grid, Point2 p) {
  return grid.cell_at(p).value_or(kOutside);
}

RouteOptions search_only(const SearchParams& search) {
  RouteOptions o;
  o.search = search;
  o.smoothing.mode = SmoothingMode::Off;
  return o;
}

}  // namespace

RoutePlanner::RoutePlanner(const PlanningMap& map)
    : map_(&map),
      astar_(map.traversable(), &map.penalty(), &map.headings()),
      smoother_(map.checker(), map.clearance(), map.params().margin) {}

Route RoutePlanner::plan(Cell start, Cell goal, const RouteOptions& options, RouteObservers observers,
                         const CancelToken* cancel) {
  options.smoothing.validate();
  Route route;
  if (options.corridor) {
    route.hierarchical = true;
    route.corridor = options.corridor->search(astar_, start, goal, options.search, options.corridor_params, cancel, observers.search);
    route.search = std::move(route.corridor.search);  // kept once, in route.search
  } else {
    route.search = astar_.search(start, goal, options.search, observers.search, cancel);
  }
  const OccupancyGrid& grid = map_->grid();
  route.path_m.reserve(route.search.path.size());
  for (const Cell c : route.search.path) route.path_m.push_back(grid.centre_of(c));
  route.metrics = measure_path(route.search.path, map_->traversable(), map_->clearance(), map_->roadway_width());
  route.raw_shape = measure_shape(route.path_m);
  if (route.search.status == SearchStatus::Found && options.smoothing.mode != SmoothingMode::Off) {
    route.smoothed = smoother_.smooth(route.path_m, options.smoothing, observers.smoothing);
    route.smoothed_shape = measure_shape(route.smoothed.points);
  }
  return route;
}

Route RoutePlanner::plan(Point2 start, Point2 goal, const RouteOptions& options, RouteObservers observers,
                         const CancelToken* cancel) {
  const OccupancyGrid& grid = map_->grid();
  return plan(cell_or_outside(grid, start), cell_or_outside(grid, goal), options, observers, cancel);
}

Route RoutePlanner::plan(Pose2 start, Point2 goal, const RouteOptions& options, RouteObservers observers,
                         const CancelToken* cancel) {
  const Point2 at{start.x, start.y};
  if (map_->grid().contains_point(at) && !map_->checker().fits(start, map_->params().margin)) {
    options.smoothing.validate();
    Route route;
    route.search.status = SearchStatus::StartBlocked;
    route.has_start_heading = true;
    return route;
  }
  Route route = plan(at, goal, options, observers, cancel);
  route.has_start_heading = true;
  if (route.search.status == SearchStatus::Found) {
    const auto& followed = route.smoothed.points.empty() ? route.path_m : route.smoothed.points;
    route.start_manoeuvre = start_manoeuvre(map_->checker(), map_->params().margin, start, followed);
  }
  return route;
}

Route RoutePlanner::plan(Cell start, Cell goal, const SearchParams& search) {
  return plan(start, goal, search_only(search));
}

Route RoutePlanner::plan(Point2 start, Point2 goal, const SearchParams& search) {
  return plan(start, goal, search_only(search));
}

}  // namespace drift
