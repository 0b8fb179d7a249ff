#pragma once
// One RoutePlanner per worker thread for the map it used last: a planner's per-cell search
// state is large (about 20 bytes a cell) and reused from search to search, so making one
// per request would cost more than many searches.
#include <memory>

#include "engine/global/route_planner.hpp"

namespace drift::app {

RoutePlanner& thread_planner_for(const std::shared_ptr<const PlanningMap>& map);

}  // namespace drift::app
