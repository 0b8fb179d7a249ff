#pragma once
// Obstacle scenarios placed relative to a planned route, for tests, experiments and the
// trainers' demonstrations: fallen ore half across the roadway, a miner walking head-on, a
// vehicle crossing at a junction, a roadway blocked wall to wall, and seeded mixes of them.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/core/polyline.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/nav/scenario.hpp"

namespace drift {

// The heading [rad] of a polyline at arc length `arc` [m] (clamped to its ends).
double heading_along(std::span<const Point2> route, double arc);

// A circle against one wall at `arc`, covering half the roadway's width there.
StaticObstacle ore_half_across(const PlanningMap& map, std::span<const Point2> route, double arc, int id);
// A rectangle 0.6 m thick across the roadway at `arc`, reaching into both walls.
StaticObstacle wall_across(const PlanningMap& map, std::span<const Point2> route, double arc, int id);
// A person (radius 0.35 m) at `arc` walking back along the route towards its start,
// keeping up to 0.9 m to their right of the route's centre as people do in a roadway.
MovingObstacle walker_head_on(const PlanningMap& map, std::span<const Point2> route, double arc, double speed, int id);
// A vehicle (radius 0.8 m) crossing the route at `arc` at right angles, timed to be there
// when a robot at robot_speed [m/s] arrives.
MovingObstacle vehicle_crossing(std::span<const Point2> route, double arc, double robot_speed, int id);
// The arc length of the widest point of the route (a junction) in [from, to] metres.
double widest_point(const PlanningMap& map, std::span<const Point2> route, double from, double to);

// A seeded mix on a route: one ore heap, one walker and one crossing vehicle at random
// places along it.
Scenario random_obstacle_scenario(const PlanningMap& map, std::span<const Point2> route, std::uint64_t seed);

}  // namespace drift
