#pragma once
// Quality measures of a planned cell path (paper section 4's comparisons).
#include <cstdint>
#include <span>

#include "engine/core/geometry.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/grid/roadway_width.hpp"

namespace drift {

struct PathMetrics {
  double length_m = 0.0;            // sum of step lengths [m]
  int inflection_points = 0;        // cells where the step direction changes
  int corner_crossings = 0;         // diagonal steps past a blocked orthogonal neighbour
  double min_clearance_m = 0.0;     // DistanceField at the path's cells [m]
  double mean_clearance_m = 0.0;
  double mean_centre_offset_m = 0.0;  // RoadwayWidth's o(n) along the path [m]
  double max_centre_offset_m = 0.0;
};

// searched: the grid the path was planned on (corner crossings are judged on it);
// clearance and width come from the map as loaded. An empty path gives all zeros.
PathMetrics measure_path(std::span<const Cell> path, const OccupancyGrid& searched,
                         const DistanceField& clearance, const RoadwayWidth& width);

// The clearance and centre-offset measures of a path in metres (a smoothed curve, or a cell
// path's centres, so the two compare): the polyline is sampled every grid cell of arc
// length, and each sample takes the values of the cell it falls in. length_m is the
// polyline's own; inflection points and corner crossings are grid notions and stay 0.
PathMetrics measure_polyline(std::span<const Point2> path, const OccupancyGrid& grid,
                             const DistanceField& clearance, const RoadwayWidth& width);

}  // namespace drift
