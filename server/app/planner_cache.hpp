#pragma once
// One RoutePlanner per worker thread for the map it used last: a planner's per-cell search
// state is large (about 20 bytes a cell) and reused from search to search, so making one
// per request would cost more than many searches.
#include <memory>

#include "engine/nav/route_planner.hpp"
#include "server/app/map_store.hpp"
#include "server/codec/request_json.hpp"

namespace drift::app {

RoutePlanner& thread_planner_for(const std::shared_ptr<const PlanningMap>& map);

// The plan a request asks for on this thread's planner: from the start pose when it has a
// heading (then the footprint must fit at it), else from the start point; by the corridor
// of the map's roadway graph when the request's search mode says so for this map's size.
Route plan_request(MapStore& store, const std::shared_ptr<const PlanningMap>& map, const codec::PlanRequest& request,
                   RouteObservers observers = {}, const CancelToken* cancel = nullptr);

}  // namespace drift::app
