#include "tests/support/geometry_check.hpp"

#include <algorithm>
#include <cmath>

namespace drift::test {

double true_clearance(const OccupancyGrid& g, Point2 p, double reach) {
  const double res = g.resolution();
  const Point2 o = g.origin();
  double best = std::min({reach, p.x - o.x, p.y - o.y, o.x + g.width() * res - p.x, o.y + g.height() * res - p.y});
  if (best <= 0.0) return 0.0;
  const int cx = static_cast<int>(std::floor((p.x - o.x) / res)), cy = static_cast<int>(std::floor((p.y - o.y) / res));
  if (g.at({cx, cy}) != CellState::Free) return 0.0;
  const int r = static_cast<int>(reach / res) + 2;
  for (int y = std::max(0, cy - r); y <= std::min(g.height() - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(g.width() - 1, cx + r); ++x) {
      if (g.at({x, y}) == CellState::Free) continue;
      const double x0 = o.x + x * res, y0 = o.y + y * res;
      const double dx = std::max({x0 - p.x, 0.0, p.x - x0 - res});
      const double dy = std::max({y0 - p.y, 0.0, p.y - y0 - res});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

}  // namespace drift::test
