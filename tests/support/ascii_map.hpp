#pragma once
// Small test maps drawn as text, top row first (the way they read): '#' occupied,
// '?' unknown, '.' free, 'S' and 'G' free cells marking a start and a goal.
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift::test {

struct AsciiMap {
  OccupancyGrid grid;
  Cell start{-1, -1};
  Cell goal{-1, -1};
};

AsciiMap parse_ascii_map(const std::vector<std::string>& rows, double resolution = 1.0);

}  // namespace drift::test
