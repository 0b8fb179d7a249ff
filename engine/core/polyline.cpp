#include "engine/core/polyline.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace drift
