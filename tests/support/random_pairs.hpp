#pragma once
// Seeded random start/goal pairs on the traversable cells of a planning map, each pair in
// the same connected region (so a path exists) and at least min_distance_m apart.
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift::test {

std::vector<std::pair<Cell, Cell>> random_pairs(const OccupancyGrid& traversable, int count,
                                                std::uint64_t seed, double min_distance_m = 10.0,
                                                double max_distance_m = 1e9);

}  // namespace drift::test
