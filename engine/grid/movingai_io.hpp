#pragma once
// Moving AI benchmark files (Sturtevant, "Benchmarks for Grid-Based Pathfinding").
//
// A .map's (0, 0) is its top-left cell. We load it without flipping: grid cell (x, y) is
// the file's column x, row y, so scenario coordinates are grid cells as they stand (the
// map then appears mirrored in world y, which no benchmark depends on). Resolution 1.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

struct MovingAiScenario {
  int bucket = 0;
  std::string map;
  int map_width = 0;
  int map_height = 0;
  Cell start;
  Cell goal;
  double optimal_length = 0.0;
  // Half a unit in the last printed digit of optimal_length: the files print ~6 digits.
  double printed_precision = 0.0;
};

// `.` `G` `S` are passable; `@` `O` `T` `W` blocked. Throws EngineError naming the problem.
OccupancyGrid parse_movingai_map(const std::string& text, std::int64_t max_cells = kDefaultMaxCells);
OccupancyGrid read_movingai_map(const std::string& path, std::int64_t max_cells = kDefaultMaxCells);

std::vector<MovingAiScenario> parse_movingai_scenarios(const std::string& text);
std::vector<MovingAiScenario> read_movingai_scenarios(const std::string& path);

}  // namespace drift
