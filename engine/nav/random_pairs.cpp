#include "engine/nav/random_pairs.hpp"

#include <cmath>
#include <queue>
#include <random>
#include <utility>

#include "engine/core/engine_error.hpp"

namespace drift {

std::vector<Cell> largest_free_region(const OccupancyGrid& grid) {
  // Label 8-connected regions of free cells (diagonals need both sides free, as in A*).
  const int w = grid.width(), h = grid.height();
  std::vector<int> region(static_cast<std::size_t>(grid.cell_count()), -1);
  std::vector<std::vector<Cell>> cells_of;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!grid.is_free({x, y}) || region[grid.index({x, y})] >= 0) continue;
      const int id = static_cast<int>(cells_of.size());
      cells_of.emplace_back();
      std::queue<Cell> q;
      q.push({x, y});
      region[grid.index({x, y})] = id;
      while (!q.empty()) {
        const Cell c = q.front();
        q.pop();
        cells_of[id].push_back(c);
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell n{c.x + dx, c.y + dy};
            if ((dx == 0 && dy == 0) || !grid.is_free(n) || region[grid.index(n)] >= 0) continue;
            if (dx != 0 && dy != 0 && (!grid.is_free({c.x + dx, c.y}) || !grid.is_free({c.x, c.y + dy}))) continue;
            region[grid.index(n)] = id;
            q.push(n);
          }
        }
      }
    }
  }
  if (cells_of.empty()) throw EngineError(ErrorCode::InvalidArgument, "the map has no free cell");
  std::size_t largest = 0;
  for (std::size_t i = 0; i < cells_of.size(); ++i) {
    if (cells_of[i].size() > cells_of[largest].size()) largest = i;
  }
  return std::move(cells_of[largest]);
}

std::vector<std::pair<Cell, Cell>> random_pairs(const OccupancyGrid& grid, int count, std::uint64_t seed,
                                                double min_distance_m, double max_distance_m) {
  const std::vector<Cell> pool = largest_free_region(grid);
  std::mt19937_64 rng(seed);
  std::vector<std::pair<Cell, Cell>> out;
  const double min_cells = min_distance_m / grid.resolution();
  const double max_cells = max_distance_m / grid.resolution();
  for (int tries = 0; static_cast<int>(out.size()) < count && tries < count * 1000; ++tries) {
    const Cell a = pool[rng() % pool.size()];
    const Cell b = pool[rng() % pool.size()];
    const double d = std::hypot(a.x - b.x, a.y - b.y);
    if (d >= min_cells && d <= max_cells) out.emplace_back(a, b);
  }
  return out;
}

}  // namespace drift
