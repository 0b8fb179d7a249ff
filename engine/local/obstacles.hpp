#pragma once
// Obstacles the robot meets that the map does not show.
// - StaticObstacle: fallen ore and the like, a circle or a polygon [m]; it is burnt into the
//   simulation's grid, so it blocks the DistanceField and any replanned route.
// - MovingObstacle: a person or a vehicle, a circle moving at a constant velocity or along
//   waypoints at a constant speed (stopping at the last, or looping).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

struct StaticObstacle {
  int id = 0;
  bool is_polygon = false;
  Point2 centre;                // circle centre [m]
  double radius = 0.0;          // circle radius [m]
  std::vector<Point2> polygon;  // at least 3 vertices [m]
};

struct MovingObstacle {
  int id = 0;
  Point2 start;                  // position at t = 0 [m]
  double radius = 0.3;           // [m]
  Point2 velocity;               // [m/s], used when there are no waypoints
  std::vector<Point2> waypoints; // visited after start, in order [m]
  double speed = 0.0;            // along the waypoints [m/s]
  bool loop = false;             // back to start after the last waypoint
  double start_time = 0.0;       // it stands still until then [s]

  Point2 position_at(double t) const;  // t [s] since the start of the run
};

// Limits: coordinates within 1e6 m, sizes positive and finite, at most 64 polygon vertices
// and 64 waypoints. Throws EngineError(InvalidArgument) naming the obstacle.
void validate(const StaticObstacle& o);
void validate(const MovingObstacle& o);

// Marks every cell whose centre lies inside the obstacle as Occupied; returns the cells
// that were free before.
std::vector<Cell> burn_into(OccupancyGrid& grid, const StaticObstacle& o);

}  // namespace drift
