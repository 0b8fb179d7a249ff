#include "engine/metrics/path_shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace drift {

namespace {

constexpr double kSharpTurn = 10.0 * std::numbers::pi / 180.0;  // [rad/m]

}  // namespace

PathShape measure_shape(std::span<const Point2> path, double spacing) {
  PathShape shape;
  if (path.size() < 2 || !(spacing > 0.0)) return shape;
  // Resample at equal arc length.
  std::vector<Point2> r{path.front()};
  double carry = 0.0;  // arc length since the last resampled point
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Point2 a = path[i - 1], b = path[i];
    const double seg = std::hypot(b.x - a.x, b.y - a.y);
    shape.length_m += seg;
    double at = spacing - carry;
    while (at <= seg) {
      const double t = at / seg;
      r.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
      at += spacing;
    }
    carry = seg - (at - spacing);
  }
  double sum = 0.0;
  int counted = 0;
  for (std::size_t i = 1; i + 1 < r.size(); ++i) {
    const double k = std::abs(heading_change(r[i - 1], r[i], r[i + 1])) / spacing;
    shape.max_curvature = std::max(shape.max_curvature, k);
    sum += k;
    ++counted;
    if (k > kSharpTurn) ++shape.sharp_turns;
  }
  shape.mean_abs_curvature = counted > 0 ? sum / counted : 0.0;
  return shape;
}

}  // namespace drift
