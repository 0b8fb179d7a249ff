#include "engine/grid/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"

namespace drift {

void require_within_cell_limit(std::int64_t width, std::int64_t height, std::int64_t max_cells, const std::string& what) {
  if (!within_cell_limit(width, height, max_cells)) {
    throw EngineError(ErrorCode::TooLarge, what + " of " + std::to_string(width) + " x " + std::to_string(height) +
                                               " cells exceeds the limit of " + std::to_string(max_cells) + " cells");
  }
}

OccupancyGrid::OccupancyGrid(int width, int height, double resolution, Point2 origin,
                             CellState fill, std::int64_t max_cells)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  if (width <= 0 || height <= 0) {
    throw EngineError(ErrorCode::InvalidArgument,
                      "grid size must be positive, got " + std::to_string(width) + " x " +
                          std::to_string(height));
  }
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    throw EngineError(ErrorCode::InvalidArgument,
                      "resolution must be a finite number > 0 [m/cell], got " +
                          std::to_string(resolution));
  }
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y)) {
    throw EngineError(ErrorCode::InvalidArgument, "grid origin must be finite");
  }
  require_within_cell_limit(width, height, max_cells, "grid");
  cells_ = TiledField<CellState>(width, height, fill);
}

void OccupancyGrid::fill(const CellBox& box, CellState s) {
  const CellBox b{std::max(box.x0, 0), std::max(box.y0, 0), std::min(box.x1, width_ - 1), std::min(box.y1, height_ - 1)};
  if (b.x0 <= b.x1 && b.y0 <= b.y1) cells_.fill(b.x0, b.y0, b.x1, b.y1, s);
}

Cell OccupancyGrid::cell_towards(Point2 p) const {
  // Saturated: a point far outside the grid (or NaN) gives a cell far outside it, never an
  // overflowing conversion.
  const auto index = [](double v) {
    v = std::floor(v);
    return static_cast<int>(!(v >= -1e9) ? -1e9 : (v > 1e9 ? 1e9 : v));
  };
  return {index((p.x - origin_.x) / resolution_), index((p.y - origin_.y) / resolution_)};
}

std::optional<Cell> OccupancyGrid::cell_at(Point2 p) const {
  const Cell c = cell_towards(p);
  if (!contains(c)) return std::nullopt;
  return c;
}

bool OccupancyGrid::is_free_at(Point2 p) const {
  const std::optional<Cell> c = cell_at(p);
  return c && at(*c) == CellState::Free;
}

OccupancyGrid::CellBox OccupancyGrid::cells_within(Point2 lo, Point2 hi) const {
  const Cell a = cell_towards(lo), b = cell_towards(hi);
  return {std::max(0, a.x), std::max(0, a.y), std::min(width_ - 1, b.x), std::min(height_ - 1, b.y)};
}

Point2 OccupancyGrid::centre_of(Cell c) const {
  return {origin_.x + (c.x + 0.5) * resolution_, origin_.y + (c.y + 0.5) * resolution_};
}

std::int64_t OccupancyGrid::count(CellState s) const {
  const StateCounts n = counts();
  return s == CellState::Free ? n.free : (s == CellState::Occupied ? n.occupied : n.unknown);
}

void OccupancyGrid::StateCounts::add(std::span<const CellState> cells) {
  std::int64_t n[256] = {};  // every byte value, so no cell can index past it
  for (const CellState c : cells) ++n[static_cast<std::uint8_t>(c)];
  free += n[static_cast<std::uint8_t>(CellState::Free)];
  occupied += n[static_cast<std::uint8_t>(CellState::Occupied)];
  unknown += n[static_cast<std::uint8_t>(CellState::Unknown)];
}

OccupancyGrid::StateCounts OccupancyGrid::counts() const {
  StateCounts c;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_;) {
      const TiledField<CellState>::Run r = cells_.run_at({x, y});
      if (r.cells) {
        c.add({r.cells, static_cast<std::size_t>(r.n)});
      } else if (r.value == CellState::Free) {
        c.free += r.n;
      } else if (r.value == CellState::Occupied) {
        c.occupied += r.n;
      } else if (r.value == CellState::Unknown) {
        c.unknown += r.n;
      }
      x += r.n;
    }
  }
  return c;
}

bool line_of_sight(const OccupancyGrid& g, Point2 a, Point2 b) {
  const int steps = static_cast<int>(std::ceil(distance(a, b) / (0.5 * g.resolution())));
  for (int k = 1; k < steps; ++k) {
    const double u = static_cast<double>(k) / steps;
    const Point2 q{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
    if (!g.is_free_at(q)) return false;
  }
  return true;
}

}  // namespace drift
