#include "engine/nav/scenario_generator.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace drift {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The free distance from p along direction (dx, dy) to the first non-free cell [m].
double free_run(const PlanningMap& map, Point2 p, double dx, double dy) {
  const double step = 0.5 * map.grid().resolution();
  double d = 0.0;
  while (d < 50.0) {
    const Point2 q{p.x + d * dx, p.y + d * dy};
    if (!map.grid().is_free(map.grid().cell_at(q)) || !map.grid().contains_point(q)) break;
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
  const double width = std::min(left + right, static_cast<double>(map.roadway_width().width_at(map.grid().cell_at(p))));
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
  const double h = heading_along(route, arc) + 0.5 * kPi;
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
    if (!map.grid().contains_point(p)) continue;
    const double w = map.roadway_width().width_at(map.grid().cell_at(p));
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

}  // namespace drift
