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

}  // namespace drift::app
