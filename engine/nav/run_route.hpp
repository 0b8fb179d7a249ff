#pragma once
// Where a simulated run's global route comes from: improved A* plus smoothing from the
// robot's position to the goal, starting, when the robot stands where its footprint does
// not fit (stopped close to an obstacle), from the nearest cell within a metre where it does.
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/nav/fusion_params.hpp"
#include "engine/nav/route_planner.hpp"

namespace drift {

// The route in metres, its first point `from`; empty when there is none.
std::vector<Point2> plan_run_route(RoutePlanner& planner, Point2 from, Point2 to, const SimulationParams& params);

}  // namespace drift
