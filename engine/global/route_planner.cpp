#include "engine/global/route_planner.hpp"

#include <limits>

namespace drift {

namespace {

// A cell guaranteed to be outside any grid, for points outside the map or non-finite.
constexpr Cell kOutside{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};

Cell cell_or_outside(const OccupancyGrid& grid, Point2 p) {
  return grid.contains_point(p) ? grid.cell_at(p) : kOutside;
}

}  // namespace

RoutePlanner::RoutePlanner(const PlanningMap& map)
    : map_(&map), astar_(map.traversable(), map.penalty()) {}

Route RoutePlanner::plan(Cell start, Cell goal, const SearchParams& params,
                         SearchObserver* observer, const CancelToken* cancel) {
  Route route;
  route.search = astar_.search(start, goal, params, observer, cancel);
  const OccupancyGrid& grid = map_->grid();
  route.path_m.reserve(route.search.path.size());
  for (const Cell c : route.search.path) route.path_m.push_back(grid.centre_of(c));
  route.metrics = measure_path(route.search.path, map_->traversable(), map_->clearance(),
                               map_->roadway_width());
  return route;
}

Route RoutePlanner::plan(Point2 start, Point2 goal, const SearchParams& params,
                         SearchObserver* observer, const CancelToken* cancel) {
  const OccupancyGrid& grid = map_->grid();
  return plan(cell_or_outside(grid, start), cell_or_outside(grid, goal), params, observer, cancel);
}

}  // namespace drift
