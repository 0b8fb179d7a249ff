#pragma once
// Independent geometry for tests: the exact distance from a point to the nearest non-free
// cell square (or the map edge), by brute force over the cells within reach, with none of
// the engine's own footprint code.
#include "engine/core/geometry.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift::test {

// Returns at most `reach` (and exactly the distance when it is below reach).
double true_clearance(const OccupancyGrid& grid, Point2 p, double reach);

}  // namespace drift::test
