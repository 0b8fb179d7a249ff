#pragma once
// Seeded random start/goal pairs for experiments and tests: cells of the largest connected
// region of free cells (so a path exists), min_distance_m to max_distance_m apart; on a
// planning map, connected the way A* steps with the footprint's heading masks (exact for
// footprints symmetric front to back, as the default chassis is), at cells where the
// footprint fits at every grid heading.
// Throws EngineError(InvalidArgument) when the grid has no free cell.
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

// The cells of the largest 8-connected region of free cells (a diagonal step needs both
// orthogonal neighbours free, and with heading masks a step its bit, as in the search).
std::vector<Cell> largest_free_region(const OccupancyGrid& grid, const TiledField<std::uint8_t>* headings = nullptr);

std::vector<std::pair<Cell, Cell>> random_pairs(const OccupancyGrid& traversable, int count,
                                                std::uint64_t seed, double min_distance_m = 10.0,
                                                double max_distance_m = 1e9,
                                                const TiledField<std::uint8_t>* headings = nullptr);
std::vector<std::pair<Cell, Cell>> random_pairs(const PlanningMap& map, int count, std::uint64_t seed,
                                                double min_distance_m = 10.0, double max_distance_m = 1e9);

}  // namespace drift
