#include "engine/robot/heading_masks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/grid/grid_directions.hpp"
#include "engine/robot/footprint_checker.hpp"

namespace drift {

namespace {

struct StampCell {
  int dx, dy;
  double centre_distance;  // from the footprint's cell centre to this cell's centre [m]
};

// The cells whose squares come within `margin` of the footprint standing on the centre of
// cell (0, 0) at `heading`, nearest first.
std::vector<StampCell> stamp(const Footprint& footprint, double heading, double margin, double res) {
  const ConvexPolygon body = posed(footprint.body(), {0.0, 0.0, heading});
  const int n = heading_mask_reach(footprint, margin, res);
  std::vector<StampCell> cells;
  for (int j = -n; j <= n; ++j) {
    for (int i = -n; i <= n; ++i) {
      const double x0 = (i - 0.5) * res, y0 = (j - 0.5) * res;
      double d;
      if (footprint.is_circle()) {
        const double dx = std::max({x0, 0.0, -x0 - res}), dy = std::max({y0, 0.0, -y0 - res});
        d = std::max(0.0, std::hypot(dx, dy) - footprint.radius());
      } else {
        d = distance_to_square(body, x0, y0, res);
      }
      if (d <= margin + kClearanceTolerance) cells.push_back({i, j, std::hypot(i, j) * res});
    }
  }
  std::sort(cells.begin(), cells.end(),
            [](const StampCell& a, const StampCell& b) { return a.centre_distance < b.centre_distance; });
  return cells;
}

}  // namespace

int heading_mask_reach(const Footprint& footprint, double margin, double resolution) {
  return static_cast<int>(std::ceil((footprint.circumscribed_radius() + margin) / resolution)) + 1;
}

std::vector<std::uint8_t> heading_masks(const OccupancyGrid& grid, const DistanceField& clearance,
                                        const Footprint& footprint, double margin) {
  std::vector<std::uint8_t> masks(static_cast<std::size_t>(grid.cell_count()), 0);
  update_heading_masks(masks, grid, clearance, footprint, margin, {0, 0, grid.width() - 1, grid.height() - 1});
  return masks;
}

void update_heading_masks(std::vector<std::uint8_t>& masks, const OccupancyGrid& grid, const DistanceField& clearance,
                          const Footprint& footprint, double margin, OccupancyGrid::CellBox box) {
  const double res = grid.resolution();
  const int headings = footprint.is_circle() ? 1 : 8;
  std::vector<std::vector<StampCell>> stamps;
  for (int d = 0; d < headings; ++d) stamps.push_back(stamp(footprint, kGridHeading[d], margin, res));
  const double inner = footprint.inscribed_radius(), outer = footprint.circumscribed_radius();
  const double half_diagonal = std::numbers::sqrt2 * 0.5 * res;
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const std::size_t k = static_cast<std::size_t>(grid.index({x, y}));
      masks[k] = 0;
      if (grid.cells()[k] != CellState::Free) continue;
      const double d = clearance.values()[k];
      // The distance alone decides most cells (as FootprintChecker::gap's bounds do).
      if (d - half_diagonal - outer > margin + 2.0 * kClearanceTolerance) {
        masks[k] = kAllHeadings;
        continue;
      }
      if (d - inner <= margin + kClearanceTolerance) continue;
      std::uint8_t mask = 0;
      for (int h = 0; h < headings; ++h) {
        // Cells nearer than the nearest obstacle centre are free: start the stamp beyond them.
        const auto& s = stamps[h];
        auto it = std::lower_bound(s.begin(), s.end(), d - 1e-6,
                                   [](const StampCell& c, double v) { return c.centre_distance < v; });
        bool ok = true;
        for (; it != s.end() && ok; ++it) ok = grid.is_free({x + it->dx, y + it->dy});
        if (ok) mask |= static_cast<std::uint8_t>(1u << h);
      }
      masks[k] = footprint.is_circle() ? (mask ? kAllHeadings : 0) : mask;
    }
  }
}

}  // namespace drift
