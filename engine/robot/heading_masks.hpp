#pragma once
// Heading masks: for every cell, which of the eight grid headings the footprint may stand
// at on the cell's centre, by the one clearance rule (FootprintChecker::fits), so that A*
// can check the oriented body on every step at the cost of a bit test.
//
// Bit d (grid_directions.hpp) is set when the footprint at the cell's centre, facing step d,
// keeps more than `margin` [m] from every non-free square and the map edge. Computed with
// one stamp of cell offsets per heading; cells whose distance alone decides are not stamped.
#include <cstdint>

#include "engine/core/tiled_field.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/robot/footprint.hpp"

namespace drift {

inline constexpr std::uint8_t kAllHeadings = 0xFF;
// One byte a cell, in tiles; 0 (the fill) for cells the robot cannot stand on at any grid
// heading.
using HeadingMasks = TiledField<std::uint8_t>;

HeadingMasks heading_masks(const OccupancyGrid& grid, const DistanceField& clearance, const Footprint& footprint,
                           double margin);

// The same for the cells of one box on the grid only, written into masks (a map's worth):
// what a change of the grid and clearance inside the box needs.
void update_heading_masks(HeadingMasks& masks, const OccupancyGrid& grid, const DistanceField& clearance,
                          const Footprint& footprint, double margin, OccupancyGrid::CellBox box);

// How far [cells] a change of the grid reaches into the masks: a cell's mask reads the
// cells within this many steps of it.
int heading_mask_reach(const Footprint& footprint, double margin, double resolution);

}  // namespace drift
