#include "engine/nav/scenario_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/agents/agent_router.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/local/obstacles.hpp"

namespace drift {

namespace {


// The free distance from p along direction (dx, dy) to the first non-free cell [m].
double free_run(const PlanningMap& map, Point2 p, double dx, double dy) {
  const double step = 0.5 * map.grid().resolution();
  double d = 0.0;
  while (d < 50.0) {
    const Point2 q{p.x + d * dx, p.y + d * dy};
    if (!map.grid().is_free_at(q)) break;
    d += step;
  }
  return d;
}

double uniform(std::mt19937_64& rng, double a, double b) {
  return a + (b - a) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace

double heading_along(std::span<const Point2> route, double arc) {
  const Point2 a = point_along(route, arc - 0.5), b = point_along(route, arc + 0.5);
  return std::atan2(b.y - a.y, b.x - a.x);
}

StaticObstacle ore_half_across(const PlanningMap& map, std::span<const Point2> route, double arc, int id) {
  const Point2 p = point_along(route, arc);
  const double h = heading_along(route, arc);
  const double nx = -std::sin(h), ny = std::cos(h);
  const double left = free_run(map, p, nx, ny), right = free_run(map, p, -nx, -ny);
  // At a junction the perpendicular run is long: take the roadway's own width there.
  const double width = std::min(left + right, static_cast<double>(map.roadway_width().width_at(map.grid().cell_towards(p))));
  // Against the nearer wall: the route itself is covered, the far half stays open.
  const double side = left < right ? 1.0 : -1.0;
  const double wall = left < right ? left : right;
  StaticObstacle o;
  o.id = id;
  o.radius = std::clamp(0.25 * width, 0.3, 1.5);
  o.centre = {p.x + side * nx * (wall - o.radius), p.y + side * ny * (wall - o.radius)};
  return o;
}

StaticObstacle wall_across(const PlanningMap& map, std::span<const Point2> route, double arc, int id) {
  const Point2 p = point_along(route, arc);
  const double h = heading_along(route, arc);
  const double tx = std::cos(h), ty = std::sin(h), nx = -ty, ny = tx;
  const double reach = std::max(free_run(map, p, nx, ny), free_run(map, p, -nx, -ny)) + 1.0;
  StaticObstacle o;
  o.id = id;
  o.is_polygon = true;
  const double half = 0.3;
  o.polygon = {{p.x - tx * half - nx * reach, p.y - ty * half - ny * reach},
               {p.x + tx * half - nx * reach, p.y + ty * half - ny * reach},
               {p.x + tx * half + nx * reach, p.y + ty * half + ny * reach},
               {p.x - tx * half + nx * reach, p.y - ty * half + ny * reach}};
  return o;
}

MovingObstacle walker_head_on(const PlanningMap& map, std::span<const Point2> route, double arc, double speed, int id) {
  MovingObstacle o;
  o.id = id;
  o.radius = 0.35;
  // Walking against the route, their right is the route's left.
  auto keep_right = [&](double a) {
    const Point2 p = point_along(route, a);
    const double h = heading_along(route, a);
    const double nx = -std::sin(h), ny = std::cos(h);
    const double room = free_run(map, p, nx, ny) - o.radius - 0.2;
    const double off = std::clamp(room, 0.0, 0.9);
    return Point2{p.x + off * nx, p.y + off * ny};
  };
  o.start = keep_right(arc);
  for (double a = arc - 2.0; a > 0.0; a -= 2.0) o.waypoints.push_back(keep_right(a));
  o.waypoints.push_back(keep_right(0.0));
  o.speed = speed;
  return o;
}

MovingObstacle vehicle_crossing(std::span<const Point2> route, double arc, double robot_speed, int id) {
  const Point2 p = point_along(route, arc);
  const double h = heading_along(route, arc) + 0.5 * std::numbers::pi;
  const double speed = 1.0, approach = 6.0;
  MovingObstacle o;
  o.id = id;
  o.radius = 0.8;
  o.start = {p.x - approach * std::cos(h), p.y - approach * std::sin(h)};
  o.waypoints = {{p.x + approach * std::cos(h), p.y + approach * std::sin(h)}};
  o.speed = speed;
  o.start_time = std::max(0.0, arc / robot_speed - approach / speed);
  return o;
}

double widest_point(const PlanningMap& map, std::span<const Point2> route, double from, double to) {
  double best_arc = 0.5 * (from + to), best_width = -1.0;
  for (double a = from; a <= to; a += 0.5) {
    const Point2 p = point_along(route, a);
    const std::optional<Cell> c = map.grid().cell_at(p);
    if (!c) continue;
    const double w = map.roadway_width().width_at(*c);
    if (w > best_width) {
      best_width = w;
      best_arc = a;
    }
  }
  return best_arc;
}

Scenario random_obstacle_scenario(const PlanningMap& map, std::span<const Point2> route, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double len = route_length(route);
  Scenario s;
  s.statics.push_back(ore_half_across(map, route, uniform(rng, 0.2, 0.4) * len, 1));
  s.moving.push_back(walker_head_on(map, route, uniform(rng, 0.45, 0.7) * len, uniform(rng, 0.5, 0.9), 2));
  const double cross = widest_point(map, route, 0.15 * len, 0.85 * len);
  s.moving.push_back(vehicle_crossing(route, cross, uniform(rng, 0.7, 0.9), 3));
  return s;
}

AgentSpec miner_head_on(const PlanningMap& map, std::span<const Point2> route, double arc, double speed, int id,
                        AgentBehaviour behaviour) {
  AgentSpec a;
  a.id = id;
  a.kind = AgentKind::Miner;
  a.speed = speed;
  a.behaviour = behaviour;
  a.side = AgentSide::Right;
  const Point2 start = point_along(route, 0.0);
  // Its end: the first point back along the route at least 3 m from the robot's start.
  double end_arc = 0.0;
  while (end_arc < arc && std::hypot(point_along(route, end_arc).x - start.x, point_along(route, end_arc).y - start.y) < 3.0) {
    end_arc += 0.5;
  }
  // Both on the route, where the robot fits: a person fits there too.
  (void)map;
  a.route = {point_along(route, arc), point_along(route, end_arc)};
  return a;
}

AgentSpec vehicle_at_junction(const PlanningMap& map, std::span<const Point2> route, double arc, double robot_speed,
                              int id, AgentBehaviour behaviour, double park_arc) {
  AgentSpec a;
  a.id = id;
  a.kind = AgentKind::Vehicle;
  a.speed = 2.0;
  a.behaviour = behaviour;
  a.side = AgentSide::Right;
  const AgentRouter router(map.grid(), map.clearance(), &map.penalty());
  const double len = route_length(route);
  // A narrow roadway takes a narrower vehicle (a utility car), down to 1 m wide.
  while (a.width > 1.0 && !router.fits(a, point_along(route, arc))) {
    a.width -= 0.1;
    a.length = 2.0 * a.width;
  }
  // The nearest point of the route to `from_arc`, stepping towards `arc`, where it fits.
  auto on_route = [&](double from_arc) {
    const double step = from_arc > arc ? -0.5 : 0.5;
    double s = from_arc;
    while (std::abs(s - arc) > 0.5 && !router.fits(a, point_along(route, s))) s += step;
    return point_along(route, s);
  };
  const Point2 p = point_along(route, arc);
  const double h = heading_along(route, arc);
  const double nx = -std::sin(h), ny = std::cos(h);
  // Down the side roadway, each way: the farthest point within 12 m along the normal.
  auto side_point = [&](double sign) {
    Point2 best{0, 0};
    bool found = false;
    for (double d = 4.0; d <= 12.0; d += 0.5) {
      const Point2 q{p.x + sign * nx * d, p.y + sign * ny * d};
      if (!router.fits(a, q)) break;
      best = q, found = true;
    }
    return std::make_pair(found, best);
  };
  const auto [left_ok, left] = side_point(1.0);
  const auto [right_ok, right] = side_point(-1.0);
  const double approach = a.speed;
  const Point2 park = on_route(std::min(park_arc, arc));  // past the robot, clear of the roadway ahead
  if (left_ok || right_ok) {
    // Across to the other side roadway, or, at a T, turning onto the route towards the robot
    // and on past it (a vehicle that parked on the route ahead would close the roadway).
    const Point2 from = left_ok ? left : right;
    a.route = {from, p, left_ok && right_ok ? right : park};
    a.start_time = std::max(0.0, arc / robot_speed - std::hypot(from.x - p.x, from.y - p.y) / approach);
  } else {
    // No side roadway: it comes down the route, from 15 m beyond the meeting point, and on
    // past the robot.
    const double from_arc = std::min(len, arc + 15.0);
    a.route = {on_route(from_arc), p, park};
    a.start_time = std::max(0.0, arc / robot_speed - (from_arc - arc) / approach);
  }
  return a;
}

Scenario random_agent_scenario(const PlanningMap& map, std::span<const Point2> route, std::uint64_t seed,
                               AgentBehaviour behaviour) {
  std::mt19937_64 rng(seed);
  const double len = route_length(route);
  Scenario s;
  const double ore = uniform(rng, 0.2, 0.4) * len;
  s.statics.push_back(ore_half_across(map, route, ore, 1));
  AgentSpec miner = miner_head_on(map, route, uniform(rng, 0.45, 0.7) * len, uniform(rng, 0.5, 1.5), 2, behaviour);
  // The vehicle meets the robot well clear of the ore (the vehicle's route must not run into it).
  const double cross = widest_point(map, route, std::max(0.15 * len, ore + 8.0), 0.85 * len);
  AgentSpec vehicle = vehicle_at_junction(map, route, cross, uniform(rng, 0.7, 0.9), 3, behaviour, ore + 5.0);
  // Each agent must find its way round the ore as the simulation will route it: where the
  // ore leaves a miner no way past, the miner turns back short of it; a vehicle that cannot
  // make its way is left out.
  OccupancyGrid world = map.grid();
  DistanceField clearance = map.clearance();
  clearance.add_blocked_cells(burn_into(world, s.statics.front()), 10.0);
  const AgentRouter router(world, clearance, &map.penalty());
  auto routes = [&](const AgentSpec& a) {
    try {
      router.route(a, 0);
      return true;
    } catch (const EngineError&) {
      return false;
    }
  };
  if (!routes(miner)) miner.route.back() = point_along(route, std::min(ore + 3.0, 0.5 * (ore + len)));
  if (routes(miner)) s.agents.push_back(miner);
  if (routes(vehicle)) s.agents.push_back(vehicle);
  return s;
}

Scenario demonstration_scenario(const PlanningMap& map, std::span<const Point2> route, Demonstration kind) {
  const double len = route_length(route);
  Scenario s;
  switch (kind) {
    case Demonstration::Ore: s.statics.push_back(ore_half_across(map, route, 0.4 * len, 1)); break;
    case Demonstration::Miner: s.agents.push_back(miner_head_on(map, route, 0.6 * len, 1.2, 1)); break;
    case Demonstration::Vehicle:
      s.agents.push_back(vehicle_at_junction(map, route, widest_point(map, route, 0.3 * len, 0.8 * len), 0.85, 1));
      break;
    case Demonstration::Blocked: s.statics.push_back(wall_across(map, route, 0.5 * len, 1)); break;
  }
  return s;
}

}  // namespace drift
