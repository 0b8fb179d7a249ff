#include "engine/grid/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "engine/grid/squared_distance.hpp"

namespace drift {

DistanceField::DistanceField(const OccupancyGrid& grid, int strip_rows)
    : width_(grid.width()), height_(grid.height()), resolution_(grid.resolution()), values_(width_, height_, 0.0f) {
  const int w = width_, h = height_;
  const int rows = std::max(1, std::min(strip_rows, h));
  const int strips = (h + rows - 1) / rows;
  std::vector<CellState> row(static_cast<std::size_t>(w));
  auto read_row = [&](int y) { grid.copy_row(y, 0, w, row.data()); };
  auto blocked = [&](int x) { return row[static_cast<std::size_t>(x)] != CellState::Free; };
  // Along the columns: the nearest non-free row above and below each cell, the map's edge
  // counting as non-free. From the bottom up first, keeping for each strip only the first
  // non-free row past its end (h: the edge); then strip by strip from the top.
  std::vector<int> below(static_cast<std::size_t>(strips) * w);
  std::vector<int> next(static_cast<std::size_t>(w), h);
  for (int y = h - 1; y >= 0; --y) {
    if (y == h - 1 || (y + 1) % rows == 0) std::copy(next.begin(), next.end(), below.begin() + static_cast<std::ptrdiff_t>(y / rows) * w);
    read_row(y);
    for (int x = 0; x < w; ++x) {
      if (blocked(x)) next[static_cast<std::size_t>(x)] = y;
    }
  }
  std::vector<int> above(static_cast<std::size_t>(w), -1);
  std::vector<std::int64_t> column(static_cast<std::size_t>(rows) * w);  // squared, for the strip's rows
  // Along the rows, with the edge's columns either side.
  std::vector<std::int64_t> f(static_cast<std::size_t>(w) + 2, 0), d2(static_cast<std::size_t>(w) + 2);
  SquaredDistance1D rows_transform;
  const auto res = static_cast<float>(resolution_);
  for (int s = 0; s < strips; ++s) {
    const int y0 = s * rows, y1 = std::min(h, y0 + rows);
    for (int y = y0; y < y1; ++y) {
      std::int64_t* out = column.data() + static_cast<std::size_t>(y - y0) * w;
      read_row(y);
      for (int x = 0; x < w; ++x) {
        if (blocked(x)) above[static_cast<std::size_t>(x)] = y;
        out[x] = y - above[static_cast<std::size_t>(x)];
      }
    }
    std::copy(below.begin() + static_cast<std::ptrdiff_t>(s) * w, below.begin() + static_cast<std::ptrdiff_t>(s + 1) * w, next.begin());
    for (int y = y1 - 1; y >= y0; --y) {
      std::int64_t* out = column.data() + static_cast<std::size_t>(y - y0) * w;
      read_row(y);
      for (int x = 0; x < w; ++x) {
        if (blocked(x)) next[static_cast<std::size_t>(x)] = y;
        const std::int64_t d = std::min<std::int64_t>(out[x], next[static_cast<std::size_t>(x)] - y);
        out[x] = d * d;
      }
    }
    for (int y = y0; y < y1; ++y) {
      std::copy_n(column.data() + static_cast<std::size_t>(y - y0) * w, w, f.begin() + 1);
      rows_transform.transform(f, d2);
      for (int x = 0; x < w; ++x) {
        if (d2[static_cast<std::size_t>(x) + 1] > 0) values_.set({x, y}, root_of(d2[static_cast<std::size_t>(x) + 1]) * res);
      }
    }
  }
}

float DistanceField::largest() const { return std::max(0.0f, values_.largest()); }

OccupancyGrid::CellBox DistanceField::add_blocked_cells(const std::vector<Cell>& cells, double reach) {
  if (cells.empty()) return {0, 0, -1, -1};
  int x0 = cells[0].x, x1 = x0, y0 = cells[0].y, y1 = y0;
  for (const Cell c : cells) {
    x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
  }
  const int r = static_cast<int>(std::ceil(reach / resolution_)) + 1;
  x0 = std::max(0, x0 - r), y0 = std::max(0, y0 - r);
  x1 = std::min(width_ - 1, x1 + r), y1 = std::min(height_ - 1, y1 + r);
  // The distance transform of the window with only the new cells as obstacles (none
  // beyond the window: the old field holds those).
  const int ww = x1 - x0 + 1, wh = y1 - y0 + 1;
  std::vector<std::uint8_t> marks(static_cast<std::size_t>(ww) * wh, 0);
  for (const Cell c : cells) {
    if (c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1) marks[static_cast<std::size_t>(c.y - y0) * ww + (c.x - x0)] = 1;
  }
  const std::vector<std::int64_t> d2 = squared_distances_to_marked(marks, ww, wh);
  const auto res = static_cast<float>(resolution_);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const float was = values_.at({x, y});
      const std::int64_t here = d2[static_cast<std::size_t>(y - y0) * ww + (x - x0)];
      if (was <= 0.0f || here == SquaredDistance1D::kFar) continue;
      const float now = root_of(here) * res;
      if (now < was) values_.set({x, y}, now);
    }
  }
  return {x0, y0, x1, y1};
}

float DistanceField::point_clearance(const OccupancyGrid& grid, Point2 p) const {
  const std::optional<Cell> c = grid.cell_at(p);
  if (!c) return 0.0f;
  const float margin = static_cast<float>(resolution_ * std::sqrt(2.0));
  return std::max(0.0f, at(*c) - margin);
}

}  // namespace drift
