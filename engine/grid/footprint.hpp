#pragma once
// The robot's circular footprint against the grid: exact geometry, with the DistanceField as
// a fast path. A disc is free when it overlaps no non-free cell's square and stays inside
// the map.
#include "engine/core/geometry.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

// The distance [m] from p to the nearest non-free cell square or the map edge, exact up to
// `enough`: once it is known to be at least `enough`, `enough` is returned. 0 for a point
// outside the map or on a non-free cell.
double clearance_at(const OccupancyGrid& grid, const DistanceField& clearance, Point2 p, double enough);

// True when p lies on a free cell and a disc of radius [m] centred there overlaps no
// non-free cell and no point outside the map.
inline bool disc_is_free(const OccupancyGrid& grid, const DistanceField& clearance, Point2 p, double radius) {
  return grid.contains_point(p) && grid.at(grid.cell_at(p)) == CellState::Free &&
         clearance_at(grid, clearance, p, radius) >= radius;
}

}  // namespace drift
