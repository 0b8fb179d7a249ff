#pragma once
// The local ground of a levelled roadway cloud: a height for each patch of the floor, so
// walls are measured above the floor beneath them on grades and ramps, and floors that pass
// over one another are told apart as levels.
//
// Method: an elevation grid grown by region growing with slope and step limits, in the
// line of the grid-based ground segmentation of Douillard et al., "On the Segmentation of
// 3D LIDAR Point Clouds" (ICRA 2011), where cells join when the height gradient between
// them is small. Each patch's points are split into vertical clusters; the bottom layer of
// each cluster is a candidate surface (the floor, a wall's foot, the roof, an upper level).
// Candidates in neighbouring patches join when their height differs by at most
// tan(max_slope) x distance + max_step. A joined part lying under another part by a roadway's
// height is a floor; one lying over another is a roof and goes. Where one patch holds two
// floors, the floors are levels, cut at the heights between them.
#include <cstdint>
#include <vector>

#include "engine/cloud/import_params.hpp"
#include "engine/cloud/voxel_thinning.hpp"

namespace drift {

// What a patch of the chosen level is.
enum class PatchKind : std::uint8_t {
  None,    // no floor of this level
  Ground,  // floor found
  Steep,   // floor found, steeper than max_slope: an obstacle
  Filled,  // no floor found, its height carried in from the floor beside it (walls, clutter)
};
// Floor was found there, drivable or not.
inline bool found_floor(PatchKind k) { return k == PatchKind::Ground || k == PatchKind::Steep; }

struct GroundParams {
  double cell = 0.5;            // patch size [m]
  double max_slope_deg = 15.0;  // steeper ground is not traversable
  double max_step = 0.2;        // a step between patches, beyond the slope [m]
  int level = -1;               // the level to keep, 0 the lowest; -1 the one with the most floor
  std::int64_t max_patches = 50'000'000;
};

struct GroundLevel {
  double floor_m2 = 0.0;
  double z_min = 0.0, z_max = 0.0;  // the floor's heights in the levelled frame [m]
};

struct GroundMap {
  double cell = 0.5;
  double origin_x = 0.0, origin_y = 0.0;  // the corner of patch (0, 0)
  int width = 0, height = 0;
  std::vector<float> z;           // the chosen level's floor height, NaN where none; filled beside the floor
  std::vector<PatchKind> kind;
  std::vector<float> roof;        // the lowest point of the roof over the chosen floor, NaN where none was found
  std::vector<GroundLevel> levels;
  int chosen = 0;
  double grade_p50_deg = 0.0, grade_p95_deg = 0.0, grade_max_deg = 0.0;
  std::int64_t footprint_patches = 0;  // patches holding any point
  std::int64_t ground_patches = 0;     // of the chosen level where floor was found (drivable or steep)
  std::int64_t steep_patches = 0;

  // The patch under (x, y), row-major; -1 outside the grid.
  std::int64_t patch_of(double x, double y) const;
};

// Throws EngineError(InvalidArgument) when no floor is found or the asked level does not exist.
GroundMap find_ground(const std::vector<ScanPoint>& points, const GroundParams& params);

// The chosen level's heights (ground and steep ground, not the filled), at most 160 a side.
GroundPreview preview_of(const GroundMap& ground);

}  // namespace drift
