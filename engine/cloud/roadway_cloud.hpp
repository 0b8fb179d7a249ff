#pragma once
// Synthetic roadway point clouds, from the same RoadwayLayout as the grid generator: the
// floor, walls and roof sampled the way a mobile lidar driven along the roadways sees them
// (density falling with the range from the nearest scan position, a few cm of range noise),
// the whole cloud tilted by a few degrees, some outlier points, a few dead ends left
// unscanned, and optional clutter (a parked vehicle, ore heaps). Optionally a grade (the
// floor rising along x over the middle 60 % of the layout, flat before and after: a ramp
// between two flat drifts) and more levels (the layout turned a quarter, x and y swapped,
// each level `level_gap` above the last, so they cross). Seeded and deterministic.
#include <cstdint>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"
#include "engine/grid/roadway_layout.hpp"

namespace drift {

struct CloudPoint {
  float x, y, z;
  float intensity;
};

struct RoadwayCloudParams {
  double height = 3.5;             // roadway height, floor to roof [m]
  double density = 150.0;          // points per square metre at the scanner [1/m^2]
  double near_range = 4.0;         // full density within this range [m]
  double max_range = 20.0;         // nothing is seen farther [m]
  double scan_spacing = 2.0;       // scan positions along the centre lines [m]
  double range_noise = 0.02;       // standard deviation [m]
  double tilt_x = 3.0, tilt_y = 2.0;  // rotation of the whole cloud [deg]
  double outlier_fraction = 0.002;
  double unscanned_dead_ends = 0.3;  // share of dead-end drifts whose far half is not scanned
  bool clutter = true;             // a parked vehicle and two ore heaps (on the lowest level)
  double grade_deg = 0.0;          // the ramp's grade, rising along +x [deg]
  int levels = 1;                  // levels crossing one another
  double level_gap = 10.0;         // floor to floor [m]
  double resolution = 0.1;         // of the ground-truth grid [m]
  std::uint64_t seed = 1;
  void validate() const;
};

struct RoadwayCloud {
  std::vector<CloudPoint> points;  // in the tilted frame
  // What an import should recover, at `resolution`, in the levelled frame (no tilt): free
  // where the floor was scanned (in sight of a scan position, within range) and no clutter
  // stands, occupied elsewhere.
  OccupancyGrid scanned_truth;
  OccupancyGrid layout_truth;      // the whole layout, scanned or not
  std::vector<OccupancyGrid> level_truths;  // scanned_truth of each level, lowest first
};

// The floor's height at x on a layout this wide, for a grade (0 before the ramp).
double ramp_height(double x, double extent_x, double grade_deg);

RoadwayCloud generate_roadway_cloud(const RoadwayLayout& layout, const RoadwayCloudParams& params);

}  // namespace drift
