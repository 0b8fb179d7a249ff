#include "engine/grid/roadway_width.hpp"

#include <cmath>
#include <limits>
#include <unordered_map>

namespace drift {

namespace {

constexpr int kDirections[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};  // the order W's ties follow

double step_of(const OccupancyGrid& grid, int dx, int dy) {
  return grid.resolution() * std::sqrt(double(dx * dx + dy * dy));
}

// The chord through a run of `length` free cells, offered to its cell `i`: kept if shorter
// than what the cell has (the one rule for W and o, for the whole grid and for an update).
void offer(std::size_t k, int length, int i, double step, std::vector<float>& width_m, std::vector<float>& offset_m) {
  const float chord = static_cast<float>(length * step);
  if (chord < width_m[k]) {
    width_m[k] = chord;
    offset_m[k] = static_cast<float>(std::abs(i - (length - 1) / 2.0) * step);
  }
}

// Walks every line of the grid in direction (dx, dy) and, for each free run, offers each of
// its cells the run's chord length and the cell's offset from the run's midpoint.
void scan_direction(const OccupancyGrid& grid, int dx, int dy, std::vector<float>& width_m,
                    std::vector<float>& offset_m) {
  const int w = grid.width();
  const int h = grid.height();
  const double step = step_of(grid, dx, dy);
  auto offer_run = [&](Cell first, int length) {
    for (int i = 0; i < length; ++i) {
      offer(static_cast<std::size_t>(first.y + i * dy) * w + (first.x + i * dx), length, i, step, width_m, offset_m);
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

// The free run through free cell c in direction (dx, dy): its first cell and length.
std::pair<Cell, int> run_through(const OccupancyGrid& grid, Cell c, int dx, int dy) {
  Cell first = c;
  while (grid.is_free({first.x - dx, first.y - dy})) first = {first.x - dx, first.y - dy};
  int length = 1;
  while (grid.is_free({first.x + length * dx, first.y + length * dy})) ++length;
  return {first, length};
}

}  // namespace

RoadwayWidth::RoadwayWidth(const OccupancyGrid& grid) : width_(grid.width()), height_(grid.height()) {
  const auto n = static_cast<std::size_t>(grid.cell_count());
  width_m_.assign(n, std::numeric_limits<float>::infinity());
  offset_m_.assign(n, 0.0f);
  for (const auto& [dx, dy] : kDirections) scan_direction(grid, dx, dy, width_m_, offset_m_);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(width_m_[k])) width_m_[k] = 0.0f;
  }
}

std::vector<Cell> RoadwayWidth::block(const OccupancyGrid& grid, std::span<const Cell> blocked) {
  // The cells whose chord in some direction ran through a blocked cell: the free runs beside
  // it in the grid after the change. Each keeps the runs found for it, so a long roadway's
  // run is walked once, not once a cell.
  struct Run {
    int length = 0, i = 0;  // 0: not found yet
  };
  struct Changed {
    Cell c;
    Run runs[4];
  };
  std::vector<Changed> changed;
  std::unordered_map<std::size_t, std::size_t> position;  // cell index -> changed
  auto list = [&](Cell c) -> Changed& {
    const auto [it, added] = position.try_emplace(idx(c), changed.size());
    if (added) changed.push_back({c, {}});
    return changed[it->second];
  };
  for (const Cell b : blocked) {
    if (!grid.contains(b) || grid.at(b) == CellState::Free) continue;
    list(b);
    for (int d = 0; d < 4; ++d) {
      const auto [dx, dy] = kDirections[d];
      for (const int side : {-1, 1}) {
        const Cell n{b.x + side * dx, b.y + side * dy};
        if (!grid.is_free(n)) continue;
        if (const auto it = position.find(idx(n)); it != position.end() && changed[it->second].runs[d].length > 0) continue;
        const auto [first, length] = run_through(grid, n, dx, dy);
        for (int i = 0; i < length; ++i) list({first.x + i * dx, first.y + i * dy}).runs[d] = {length, i};
      }
    }
  }
  // Each of them again from scratch, its four chords in the constructor's order.
  for (Changed& ch : changed) {
    const std::size_t k = idx(ch.c);
    width_m_[k] = std::numeric_limits<float>::infinity();
    offset_m_[k] = 0.0f;
    if (grid.at(ch.c) == CellState::Free) {
      for (int d = 0; d < 4; ++d) {
        const auto [dx, dy] = kDirections[d];
        Run run = ch.runs[d];
        if (run.length == 0) {
          const auto [first, length] = run_through(grid, ch.c, dx, dy);
          run = {length, dx != 0 ? ch.c.x - first.x : ch.c.y - first.y};
        }
        offer(k, run.length, run.i, step_of(grid, dx, dy), width_m_, offset_m_);
      }
    }
    if (!std::isfinite(width_m_[k])) width_m_[k] = 0.0f;
  }
  std::vector<Cell> cells;
  cells.reserve(changed.size());
  for (const Changed& ch : changed) cells.push_back(ch.c);
  return cells;
}

}  // namespace drift
