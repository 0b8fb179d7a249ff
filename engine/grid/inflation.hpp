#pragma once
// Inflation by the robot radius: the grid a robot's centre may occupy.
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

// A free cell stays free when its clearance is at least radius + half a cell diagonal: then
// a disc of the robot's radius [m] at the cell's centre overlaps no obstacle cell's square,
// whichever side it lies on. Every other cell (occupied, unknown, too close) is Occupied.
// Throws EngineError for a negative or non-finite radius.
OccupancyGrid inflate(const OccupancyGrid& grid, const DistanceField& clearance, double radius);

}  // namespace drift
