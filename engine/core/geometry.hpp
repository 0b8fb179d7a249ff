#pragma once
// Value types that carry their unit: Cell is a grid index, Point2 and Pose2 are metres.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace drift {

// A grid index: x is the column, y the row (row 0 is the bottom of the map in world terms).
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

// A point in world coordinates [m].
struct Point2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Point2&, const Point2&) = default;
};

// A pose in world coordinates: position [m] and heading theta [rad], counter-clockwise from +x.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// The distance [m] between two points.
inline double distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The distance [m] from p to the segment ab.
inline double point_segment_distance(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  const double ex = p.x - a.x - t * dx, ey = p.y - a.y - t * dy;
  return std::sqrt(ex * ex + ey * ey);
}

// An angle brought into [-pi, pi] [rad].
inline double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// The turn at b from the heading a -> b to the heading b -> c [rad, -pi..pi].
inline double heading_change(Point2 a, Point2 b, Point2 c) {
  return wrap_angle(std::atan2(c.y - b.y, c.x - b.x) - std::atan2(b.y - a.y, b.x - a.x));
}

}  // namespace drift
