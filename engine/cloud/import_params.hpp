#pragma once
// Parameters of the point-cloud import (paper 2.1), with defaults for a 4 m wide, 3-4 m
// high roadway scanned by a mobile lidar, and the report of one import.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"

namespace drift {

struct ImportParams {
  double resolution = 0.1;          // grid cell size [m]
  // Crop box in the cloud's own frame [m]; the default keeps everything.
  double crop_min[3] = {-1e6, -1e6, -1e6};
  double crop_max[3] = {1e6, 1e6, 1e6};
  double voxel = 0.1;               // VoxelGrid leaf [m] (the grid resolution); 0 = none
  int outlier_neighbours = 1;       // a point needs this many occupied neighbour voxels; 0 = off
  double floor_threshold = 0.06;    // RANSAC inlier distance for the floor plane [m]
  double max_floor_tilt = 15.0;     // the floor plane is within this of horizontal [deg]
  int ransac_iterations = 400;
  double floor_band = 0.15;         // after levelling, |z| below this is floor [m]
  double wall_min = 0.3;            // wall band: floor + [wall_min, wall_max] [m]; the
  double wall_max = 2.0;            //   roof (3-4 m) and the floor are not walls
  int min_wall_points = 3;          // wall points that make a cell occupied (a stray one does not)
  int close_holes = 2;              // morphological closing of free space, radius in cells
  int max_speck_cells = 2;          // occupied islands this small inside free space go
  bool keep_unknown = false;        // false: unknown cells become occupied (closed)
  std::int64_t max_cells = kDefaultMaxCells;
  std::int64_t max_points = 60'000'000;
  void validate() const;            // throws EngineError(InvalidArgument) naming the field
};

struct ImportStage {
  std::string name;
  std::int64_t points = 0;  // points after the stage
  double ms = 0.0;
};

struct ImportReport {
  std::vector<ImportStage> stages;  // load, finite, crop, downsample, outliers, floor, bands, raster
  double floor_plane[4] = {0, 0, 1, 0};  // a x + b y + c z + d = 0 in the cloud's frame, unit normal up
  double floor_tilt_deg = 0.0;      // the plane's angle from horizontal before levelling
  double levelled_tilt_deg = 0.0;   // a plane refitted to the levelled floor points
  std::int64_t floor_points = 0, wall_points = 0;
  std::int64_t free_cells = 0, occupied_cells = 0, unknown_cells = 0;
  double total_ms = 0.0;
  std::vector<std::string> fields;  // the fields the file had (x, y, z, rgb, intensity, ...)
};

}  // namespace drift
