#include "engine/core/polyline.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <utility>

namespace drift {

double route_length(std::span<const Point2> route) {
  double len = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) len += std::hypot(route[i].x - route[i - 1].x, route[i].y - route[i - 1].y);
  return len;
}

Point2 point_along(std::span<const Point2> route, double arc) {
  if (route.empty()) return {};
  double left = std::max(0.0, arc);
  for (std::size_t i = 1; i < route.size(); ++i) {
    const double seg = std::hypot(route[i].x - route[i - 1].x, route[i].y - route[i - 1].y);
    if (left <= seg && seg > 0.0) {
      const double t = left / seg;
      return {route[i - 1].x + t * (route[i].x - route[i - 1].x), route[i - 1].y + t * (route[i].y - route[i - 1].y)};
    }
    left -= seg;
  }
  return route.back();
}

std::vector<Point2> simplify_polyline(std::span<const Point2> route, double tolerance) {
  if (route.size() < 3) return {route.begin(), route.end()};
  std::vector<std::uint8_t> keep(route.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, route.size() - 1}};  // no recursion: routes are long
  while (!spans.empty()) {
    const auto [a, b] = spans.back();
    spans.pop_back();
    double worst = -1.0;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double d = point_segment_distance(route[i], route[a], route[b]);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tolerance) {
      keep[at] = 1;
      spans.push_back({a, at});
      spans.push_back({at, b});
    }
  }
  std::vector<Point2> out;
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (keep[i]) out.push_back(route[i]);
  }
  return out;
}

}  // namespace drift
