#include "server/app/planner_cache.hpp"

namespace drift::app {

RoutePlanner& thread_planner_for(const std::shared_ptr<const PlanningMap>& map) {
  // The map is held with its planner, so the planner never outlives it.
  thread_local std::shared_ptr<const PlanningMap> held;
  thread_local std::unique_ptr<RoutePlanner> planner;
  if (held != map || !planner) {
    planner.reset();
    held = map;
    planner = std::make_unique<RoutePlanner>(*held);
  }
  return *planner;
}

Route plan_request(MapStore& store, const std::shared_ptr<const PlanningMap>& map, const codec::PlanRequest& request,
                   RouteObservers observers, const CancelToken* cancel) {
  RoutePlanner& planner = thread_planner_for(map);
  RouteOptions options = request.options;
  std::shared_ptr<const CorridorSearch> corridor;  // held while planning
  if (codec::hierarchical(request.search, map->grid().cell_count())) {
    corridor = store.corridor_search(request.map, map);
    options.corridor = corridor.get();
  }
  if (request.start_has_heading) return planner.plan(request.start, request.goal, options, observers, cancel);
  return planner.plan(Point2{request.start.x, request.start.y}, request.goal, options, observers, cancel);
}

}  // namespace drift::app
