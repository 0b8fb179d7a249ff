#pragma once
// The grid from the height bands: the floor's point spacing against the cells (up to 4x
// coarser, each cell takes the points of the cells round it; coarser is refused naming a
// resolution that works), a wall threshold that follows the density, floor holes inside the
// ground made floor, small unseen pockets inside free space made floor, small islands alone
// in free space dropped, free space closed (never over a wall), unknown closed as occupied
// (or kept). Fills the report's spacing, evidence radius, wall threshold, specks and cell
// counts; throws EngineError (InvalidArgument, TooLarge). Its layers are held a window of
// params.raster_window cells a side at a time, never over the whole grid; it orders the
// bands' points by window. keep_going (the share done) false stops it: no grid.
#include <functional>
#include <optional>

#include "engine/cloud/ground_map.hpp"
#include "engine/cloud/height_bands.hpp"
#include "engine/cloud/import_params.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

std::optional<OccupancyGrid> rasterise(HeightBands& bands, const GroundMap& ground, const ImportParams& params, double leaf,
                                       ImportReport& report, const std::function<bool(double)>& keep_going = {});

}  // namespace drift
