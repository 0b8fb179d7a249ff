#include "engine/nav/random_pairs.hpp"

#include <cmath>
#include <queue>
#include <random>
#include <utility>

#include "engine/core/engine_error.hpp"
#include "engine/grid/grid_directions.hpp"

namespace drift {

std::vector<Cell> largest_free_region(const OccupancyGrid& grid, const TiledField<std::uint8_t>* headings) {
  // Label 8-connected regions of free cells, stepping as A* does: diagonals need both sides
  // free, and with heading masks a step needs its heading's bit in the cell it enters.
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
        for (int d = 0; d < 8; ++d) {
          const int dx = kGridDx[d], dy = kGridDy[d];
          const Cell n{c.x + dx, c.y + dy};
          if (!grid.is_free(n) || region[grid.index(n)] >= 0) continue;
          if (headings && !((headings->at(n) >> d) & 1u)) continue;
          if (dx != 0 && dy != 0 && (!grid.is_free({c.x + dx, c.y}) || !grid.is_free({c.x, c.y + dy}))) continue;
          region[grid.index(n)] = id;
          q.push(n);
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
                                                double min_distance_m, double max_distance_m,
                                                const TiledField<std::uint8_t>* headings) {
  std::vector<Cell> pool = largest_free_region(grid, headings);
  // Ends where the robot may stand at any heading, so a route may leave or arrive any way.
  if (headings) {
    std::erase_if(pool, [&](Cell c) { return headings->at(c) != 0xFF; });
    if (pool.empty()) throw EngineError(ErrorCode::InvalidArgument, "the map has no cell where the robot can turn");
  }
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

std::vector<std::pair<Cell, Cell>> random_pairs(const PlanningMap& map, int count, std::uint64_t seed,
                                                double min_distance_m, double max_distance_m) {
  return random_pairs(map.traversable(), count, seed, min_distance_m, max_distance_m, &map.headings());
}

}  // namespace drift
