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

namespace {

// The mask of each cell, by the stamps of each heading; for free cells (clearance d > 0).
class MaskRule {
 public:
  MaskRule(const OccupancyGrid& grid, const Footprint& footprint, double margin)
      : grid_(grid), circle_(footprint.is_circle()), margin_(margin), inner_(footprint.inscribed_radius()),
        outer_(footprint.circumscribed_radius()), half_diagonal_(std::numbers::sqrt2 * 0.5 * grid.resolution()) {
    for (int d = 0; d < (circle_ ? 1 : 8); ++d) stamps_.push_back(stamp(footprint, kGridHeading[d], margin, grid.resolution()));
  }
  std::uint8_t mask(Cell c, double d) const {
    // The distance alone decides most cells (as FootprintChecker::gap's bounds do).
    if (d - half_diagonal_ - outer_ > margin_ + 2.0 * kClearanceTolerance) return kAllHeadings;
    if (d - inner_ <= margin_ + kClearanceTolerance) return 0;
    std::uint8_t mask = 0;
    for (std::size_t h = 0; h < stamps_.size(); ++h) {
      // Cells nearer than the nearest obstacle centre are free: start the stamp beyond them.
      const auto& s = stamps_[h];
      auto it = std::lower_bound(s.begin(), s.end(), d - 1e-6,
                                 [](const StampCell& sc, double v) { return sc.centre_distance < v; });
      bool ok = true;
      for (; it != s.end() && ok; ++it) ok = grid_.is_free({c.x + it->dx, c.y + it->dy});
      if (ok) mask |= static_cast<std::uint8_t>(1u << h);
    }
    return circle_ ? (mask ? kAllHeadings : 0) : mask;
  }

 private:
  const OccupancyGrid& grid_;
  bool circle_;
  double margin_, inner_, outer_, half_diagonal_;
  std::vector<std::vector<StampCell>> stamps_;
};

}  // namespace

HeadingMasks heading_masks(const OccupancyGrid& grid, const DistanceField& clearance, const Footprint& footprint,
                           double margin) {
  HeadingMasks masks(grid.width(), grid.height(), 0);
  const MaskRule rule(grid, footprint, margin);
  // Only the free cells, which have a clearance (the tiles it stores), get a mask.
  clearance.values().for_each_stored_cell([&](Cell c, float d) {
    if (d > 0.0f) masks.set(c, rule.mask(c, d));
  });
  return masks;
}

void update_heading_masks(HeadingMasks& masks, const OccupancyGrid& grid, const DistanceField& clearance,
                          const Footprint& footprint, double margin, OccupancyGrid::CellBox box) {
  const MaskRule rule(grid, footprint, margin);
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const float d = clearance.at({x, y});  // 0 off the free cells
      masks.set({x, y}, d > 0.0f ? rule.mask({x, y}, d) : std::uint8_t{0});
    }
  }
}

}  // namespace drift
