#include "engine/global/route_planner.hpp"

#include <limits>

namespace drift {

namespace {

// A cell guaranteed to be outside any grid, for points outside the map or non-finite.
constexpr Cell kOutside{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};

Cell cell_or_outside(const OccupancyGrid& grid, Point2 p) {
  return grid.contains_point(p) ? grid.cell_at(p) : kOutside;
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
      astar_(map.traversable(), map.penalty()),
      smoother_(map.grid(), map.clearance(), map.params().robot_radius) {}

Route RoutePlanner::plan(Cell start, Cell goal, const RouteOptions& options, RouteObservers observers,
                         const CancelToken* cancel) {
  options.smoothing.validate();
  Route route;
  route.search = astar_.search(start, goal, options.search, observers.search, cancel);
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

Route RoutePlanner::plan(Cell start, Cell goal, const SearchParams& search) {
  return plan(start, goal, search_only(search));
}

Route RoutePlanner::plan(Point2 start, Point2 goal, const SearchParams& search) {
  return plan(start, goal, search_only(search));
}

}  // namespace drift
