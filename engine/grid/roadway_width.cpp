#include "engine/grid/roadway_width.hpp"

#include <cmath>
#include <limits>

namespace drift {

namespace {

// Walks every line of the grid in direction (dx, dy) and, for each free run, offers each of
// its cells the run's chord length and the cell's offset from the run's midpoint.
void scan_direction(const OccupancyGrid& grid, int dx, int dy, std::vector<float>& width_m,
                    std::vector<float>& offset_m) {
  const int w = grid.width();
  const int h = grid.height();
  const double step = grid.resolution() * std::sqrt(double(dx * dx + dy * dy));
  auto offer_run = [&](Cell first, int length) {
    const float chord = static_cast<float>(length * step);
    const double mid = (length - 1) / 2.0;
    for (int i = 0; i < length; ++i) {
      const std::size_t k = static_cast<std::size_t>(first.y + i * dy) * w + (first.x + i * dx);
      if (chord < width_m[k]) {
        width_m[k] = chord;
        offset_m[k] = static_cast<float>(std::abs(i - mid) * step);
      }
    }
  };
  // A line starts at every cell whose predecessor (x - dx, y - dy) lies outside the grid.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (grid.contains({x - dx, y - dy})) continue;
      Cell run_start{};
      int run = 0;
      for (Cell c{x, y}; grid.contains(c); c = {c.x + dx, c.y + dy}) {
        if (grid.at(c) == CellState::Free) {
          if (run == 0) run_start = c;
          ++run;
        } else if (run > 0) {
          offer_run(run_start, run);
          run = 0;
        }
      }
      if (run > 0) offer_run(run_start, run);
    }
  }
}

}  // namespace

RoadwayWidth::RoadwayWidth(const OccupancyGrid& grid) : width_(grid.width()), height_(grid.height()) {
  const auto n = static_cast<std::size_t>(grid.cell_count());
  width_m_.assign(n, std::numeric_limits<float>::infinity());
  offset_m_.assign(n, 0.0f);
  scan_direction(grid, 1, 0, width_m_, offset_m_);
  scan_direction(grid, 0, 1, width_m_, offset_m_);
  scan_direction(grid, 1, 1, width_m_, offset_m_);
  scan_direction(grid, 1, -1, width_m_, offset_m_);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(width_m_[k])) width_m_[k] = 0.0f;
  }
}

}  // namespace drift
