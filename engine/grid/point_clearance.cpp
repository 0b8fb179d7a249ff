#include "engine/grid/point_clearance.hpp"

#include <algorithm>
#include <cmath>

namespace drift {

double clearance_at(const OccupancyGrid& grid, const DistanceField& clearance, Point2 p, double enough) {
  const std::optional<Cell> on = grid.cell_at(p);
  if (!on || grid.at(*on) != CellState::Free) return 0.0;
  const Cell c = *on;
  const double res = grid.resolution();
  const Point2 o = grid.origin();
  // The map edge is a wall.
  double best = std::min({p.x - o.x, p.y - o.y, o.x + grid.width() * res - p.x, o.y + grid.height() * res - p.y});
  // Fast path: the nearest obstacle centre is D from this cell's centre, so every obstacle
  // square is at least D - |p - centre| - half a cell diagonal away.
  const Point2 centre = grid.centre_of(c);
  const double half_diag = res * std::sqrt(0.5);
  const double off_centre = std::sqrt((p.x - centre.x) * (p.x - centre.x) + (p.y - centre.y) * (p.y - centre.y));
  const double lower = clearance.at(c) - off_centre - half_diag;
  if (lower >= std::min(best, enough)) return std::min(best, enough);
  // Exact: the nearest non-free square among the cells that could be closer than `enough`,
  // the map edge, or the square of the obstacle nearest to this cell's centre (which is at
  // most D + |p - centre| away).
  const double reach = std::min({best, enough, clearance.at(c) + off_centre});
  const int r = static_cast<int>(std::ceil(reach / res)) + 1;
  const OccupancyGrid::CellBox box{std::max(0, c.x - r), std::max(0, c.y - r), std::min(grid.width() - 1, c.x + r),
                                   std::min(grid.height() - 1, c.y + r)};
  grid.find_not_free(box, [&](int x, int y) {
    const double x0 = o.x + x * res, y0 = o.y + y * res;
    const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + res)});
    const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + res)});
    best = std::min(best, std::sqrt(dx * dx + dy * dy));
    return false;
  });
  return std::min(best, enough);
}

}  // namespace drift
