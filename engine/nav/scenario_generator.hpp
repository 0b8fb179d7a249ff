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
// places along it (scripted movers, which go through anything).
Scenario random_obstacle_scenario(const PlanningMap& map, std::span<const Point2> route, std::uint64_t seed);

// Agents placed on a route (they route themselves along the roadways):
// a miner at `arc` walking back along the route towards the robot, keeping to their right,
// to a point at least 3 m from the robot's start;
AgentSpec miner_head_on(const PlanningMap& map, std::span<const Point2> route, double arc, double speed, int id,
                        AgentBehaviour behaviour = AgentBehaviour::NonReactive);
// a 4 m x 2 m vehicle coming out of the side roadway at the junction nearest `arc` and
// crossing the route, timed to be there when a robot at robot_speed [m/s] arrives (at a T it
// turns onto the route towards the robot; when the route has no side roadway there, it comes
// down the route towards the robot instead); either way it drives on past the robot to
// `park_arc` along the route, so that it does not park in the roadway ahead of it.
AgentSpec vehicle_at_junction(const PlanningMap& map, std::span<const Point2> route, double arc, double robot_speed,
                              int id, AgentBehaviour behaviour = AgentBehaviour::NonReactive, double park_arc = 6.0);
// A seeded mix of agents on a route: one ore heap, one miner head-on and one vehicle at a
// junction, all with the given behaviour.
Scenario random_agent_scenario(const PlanningMap& map, std::span<const Point2> route, std::uint64_t seed,
                               AgentBehaviour behaviour);

// The trainers' demonstrations on a route: fallen ore half across the roadway 40 % along; a
// miner walking the roadway towards the robot from 60 % along; a vehicle coming out of the
// side roadway at the route's widest point (a junction) between 30 % and 80 %, timed to meet
// it; a roadway blocked wall to wall halfway.
enum class Demonstration { Ore, Miner, Vehicle, Blocked };
Scenario demonstration_scenario(const PlanningMap& map, std::span<const Point2> route, Demonstration kind);

}  // namespace drift
