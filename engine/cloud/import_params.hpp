#pragma once
// Parameters of the point-cloud import (paper 2.1, with a local ground), with defaults for a
// 4-6 m wide, 3-6 m high roadway scanned by a mobile or handheld lidar, and the report of
// one import.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"

namespace drift {

// How a cloud file is read: a chunk at a time where its records are fixed (binary PCD, a
// little-endian PLY's vertices), else whole by PCL.
struct CloudReadLimits {
  std::int64_t max_whole_points = 60'000'000;        // points held at once
  std::int64_t max_streamed_points = 4'000'000'000;  // in a file read in chunks
  std::int64_t chunk_points = 4'000'000;
  bool whole = false;                                // read every file whole (to compare)
};

struct ImportParams {
  double resolution = 0.1;          // grid cell size [m]
  // Crop box in the cloud's own frame [m]; the default keeps everything (and the stray
  // removal then keeps the dense part).
  double crop_min[3] = {-1e6, -1e6, -1e6};
  double crop_max[3] = {1e6, 1e6, 1e6};
  double voxel = 0.1;               // voxel leaf [m], at most the resolution; 0 = the resolution
  int outlier_neighbours = 1;       // a point needs this many occupied neighbour voxels; 0 = off
  double stray_gap = 6.0;           // parts of the scan farther than this from the rest are strays [m]
  double stray_share = 0.01;        //   when they hold less than this share of the points
  std::string up = "auto";          // auto, x, y, z, -x, -y, -z
  bool level_floor = true;          // turn the largest near-level plane level (a tilted scanner)
  double floor_threshold = 0.06;    // RANSAC inlier distance for that plane [m]
  double max_floor_tilt = 15.0;     // that plane is within this of horizontal [deg]
  int ransac_iterations = 400;
  double ground_cell = 0.5;         // patch of the local ground [m]
  double max_slope = 15.0;          // steeper ground is not traversable [deg]
  double max_step = 0.2;            // a step between patches beyond the slope [m]
  int level = -1;                   // the level to import, 0 the lowest; -1 the one with most floor
  double floor_band = 0.15;         // |height above the local floor| below this is floor [m]
  double wall_min = 0.3;            // wall band: local floor + [wall_min, wall_max] [m]; the
  double wall_max = 2.0;            //   roof (3-6 m) and the floor are not walls
  int min_wall_points = 3;          // wall points that make a cell occupied at the least (raised with density)
  int close_holes = 2;              // morphological closing of free space, radius in cells
  double max_speck_m2 = 0.3;        // occupied islands this small alone in free space go [m^2]; 0 = keep all
  double max_passer_m2 = 8.0;       // people seen as the scanner went by (floor seen under, nothing over
                                    //   wall_max), up to this size, go [m^2]; 0 = keep them
  bool keep_unknown = false;        // false: unknown cells become occupied (closed)
  int raster_window = 4096;         // the raster's layers are held a window this many cells a side at a
                                    //   time (a core and the rules' reach round it), about 14 B a cell;
                                    //   wider where the reach passes 1,536 cells (a core keeps 2/3 of it)
  std::int64_t max_cells = kDefaultMaxCells;
  CloudReadLimits read;              // its max_whole_points also bounds the voxels held
  void validate() const;            // throws EngineError(InvalidArgument) naming the field
};

// A length for a message: "0.15", "2.5", "104".
std::string format_metres(double v);

struct ImportStage {
  std::string name;
  std::int64_t points = 0;  // points after the stage
  double ms = 0.0;
};

struct ImportLevel {
  double floor_m2 = 0.0;
  double z_min = 0.0, z_max = 0.0;  // in the levelled frame [m]
};

// The chosen level's ground heights, coarse enough for a page to draw (at most 160 a side).
struct GroundPreview {
  double cell = 0.0;
  double origin[2] = {0, 0};
  int width = 0, height = 0;
  std::vector<float> z;  // row-major from the origin; NaN where no ground
};

struct ImportReport {
  std::vector<ImportStage> stages;  // load, downsample, outliers, strays, up, floor, ground, raster
  std::vector<std::string> warnings;
  std::string up_axis = "+z";       // the cloud's axis taken as up
  bool up_detected = false;         // found, not given
  double floor_plane[4] = {0, 0, 1, 0};  // the levelling plane, a x + b y + c z + d = 0 after turning up
  double floor_tilt_deg = 0.0;      // that plane's angle from horizontal before levelling
  double levelled_tilt_deg = 0.0;   // a plane refitted to the levelled, flattest floor points
  std::int64_t non_finite_points = 0, out_of_range_points = 0, outside_crop_points = 0;
  std::int64_t isolated_points = 0, stray_points = 0;
  double dense_box[6] = {0, 0, 0, 0, 0, 0};  // min x y z, max x y z of what was kept, cloud frame [m]
  double voxel_m = 0.0;             // the voxel leaf used
  double point_spacing_m = 0.0;     // on the floor, after thinning
  int evidence_radius_cells = 0;    // cells round each cell whose points count for it (sparse clouds)
  int wall_threshold = 0;           // wall-band points that made a cell occupied, after the density
  std::int64_t speck_cells = 0;     // occupied cells of small islands alone in free space, made free
  std::int64_t passer_cells = 0;    // occupied cells of people seen as the scanner went by, made free
  int raster_windows = 0;           // windows the raster worked (those with no point are skipped)
  double grade_p50_deg = 0.0, grade_p95_deg = 0.0, grade_max_deg = 0.0;
  std::int64_t steep_patches = 0;   // ground steeper than max_slope
  std::vector<ImportLevel> levels;
  int level = 0;                    // the one imported
  double floor_coverage = 0.0;      // the level's ground patches / the patches holding its points
  GroundPreview ground;
  std::int64_t floor_points = 0, wall_points = 0;
  std::int64_t free_cells = 0, occupied_cells = 0, unknown_cells = 0;
  double total_ms = 0.0;
  std::vector<std::string> fields;  // the fields the file had (x, y, z, rgb, intensity, ...)
  bool streamed = false;            // read a chunk at a time, never whole
};

}  // namespace drift
