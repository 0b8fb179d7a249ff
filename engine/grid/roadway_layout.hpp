#pragma once
// RoadwayLayout: a mine's roadway network as centre-line polylines with a width at every
// vertex, inside a rectangle. It is the ground truth shared by the grid generator and the
// synthetic point-cloud generator.
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

struct RoadwayVertex {
  Point2 centre;   // [m]
  double width_m;  // wall-to-wall width at this vertex [m]
};

struct Roadway {
  std::vector<RoadwayVertex> vertices;  // at least two
};

struct RoadwayLayout {
  double extent_x_m = 0.0;  // the map covers [0, extent_x] x [0, extent_y] [m]
  double extent_y_m = 0.0;
  std::vector<Roadway> roadways;
};

// Free inside the roadways (width interpolated linearly along each segment, rounded at the
// vertices), occupied elsewhere, and an occupied ring of one cell at the border so the map
// is closed. Throws EngineError for a bad resolution or a grid over max_cells.
OccupancyGrid rasterize_layout(const RoadwayLayout& layout, double resolution,
                               std::int64_t max_cells = kDefaultMaxCells);

}  // namespace drift
