#include "engine/local/obstacles.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/core/polyline.hpp"

namespace drift {

namespace {

constexpr double kMaxCoordinate = 1e6;
constexpr std::size_t kMaxVertices = 64;

void require(bool ok, const std::string& what, int id) {
  if (!ok) throw EngineError(ErrorCode::InvalidArgument, "obstacle " + std::to_string(id) + ": " + what);
}

bool finite_point(Point2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate;
}

bool inside_polygon(const std::vector<Point2>& poly, Point2 p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

}  // namespace

Point2 MovingObstacle::position_at(double t) const {
  t = std::max(0.0, t - start_time);
  if (waypoints.empty()) return {start.x + velocity.x * t, start.y + velocity.y * t};
  if (speed <= 0.0) return start;
  std::vector<Point2> route{start};
  route.insert(route.end(), waypoints.begin(), waypoints.end());
  if (loop) route.push_back(start);
  const double total = route_length(route);
  double d = speed * t;
  if (loop && total > 0.0) d = std::fmod(d, total);
  return point_along(route, d);
}

void validate(const StaticObstacle& o) {
  if (o.is_polygon) {
    require(o.polygon.size() >= 3 && o.polygon.size() <= kMaxVertices, "a polygon needs 3 to 64 vertices", o.id);
    for (const Point2& p : o.polygon) require(finite_point(p), "polygon vertices must be finite, within 1e6 m", o.id);
  } else {
    require(finite_point(o.centre), "the centre must be finite, within 1e6 m", o.id);
    require(std::isfinite(o.radius) && o.radius > 0.0 && o.radius <= 100.0, "radius must be in (0, 100] m", o.id);
  }
}

void validate(const MovingObstacle& o) {
  require(finite_point(o.start), "the position must be finite, within 1e6 m", o.id);
  require(std::isfinite(o.radius) && o.radius > 0.0 && o.radius <= 20.0, "radius must be in (0, 20] m", o.id);
  require(finite_point(o.velocity) && std::hypot(o.velocity.x, o.velocity.y) <= 50.0,
          "velocity must be finite, at most 50 m/s", o.id);
  require(o.waypoints.size() <= kMaxVertices, "at most 64 waypoints", o.id);
  for (const Point2& p : o.waypoints) require(finite_point(p), "waypoints must be finite, within 1e6 m", o.id);
  require(std::isfinite(o.speed) && o.speed >= 0.0 && o.speed <= 50.0, "speed must be in [0, 50] m/s", o.id);
  require(!o.waypoints.empty() || o.speed == 0.0, "speed applies to waypoints; give a velocity instead", o.id);
  require(std::isfinite(o.start_time) && o.start_time >= 0.0 && o.start_time <= 1e6, "start_time must be >= 0 s", o.id);
}

std::vector<Cell> burn_into(OccupancyGrid& grid, const StaticObstacle& o) {
  validate(o);
  double x0, x1, y0, y1;
  if (o.is_polygon) {
    x0 = x1 = o.polygon[0].x;
    y0 = y1 = o.polygon[0].y;
    for (const Point2& p : o.polygon) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  } else {
    x0 = o.centre.x - o.radius, x1 = o.centre.x + o.radius, y0 = o.centre.y - o.radius, y1 = o.centre.y + o.radius;
  }
  // The cells of the bounding box, by the grid's one world -> cell conversion.
  const auto [cx0, cy0, cx1, cy1] = grid.cells_within({x0, y0}, {x1, y1});
  std::vector<Cell> changed;
  for (int y = cy0; y <= cy1; ++y) {
    for (int x = cx0; x <= cx1; ++x) {
      const Point2 c = grid.centre_of({x, y});
      const bool in = o.is_polygon ? inside_polygon(o.polygon, c) : std::hypot(c.x - o.centre.x, c.y - o.centre.y) <= o.radius;
      if (in && grid.at({x, y}) == CellState::Free) {
        grid.set({x, y}, CellState::Occupied);
        changed.push_back({x, y});
      }
    }
  }
  return changed;
}

}  // namespace drift
