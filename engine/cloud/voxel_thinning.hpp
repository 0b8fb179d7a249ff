#pragma once
// Voxel thinning that cannot overflow, and the removal of what is not the dense scan.
//
// Points are keyed by their voxel, 21 bits an axis around the scan's centre, sorted and
// averaged: memory follows the points, never the extent (1 km x 1 km x 200 m at 0.1 m is
// 2e11 voxels, almost all empty). Then the isolated voxels go (a radius outlier removal
// with the radius one voxel), and the stray returns far from the dense scan: coarse cells
// joined across small gaps, and the parts holding a tiny share of the points dropped.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace drift {

struct ScanPoint {
  float x, y, z;
};

// Points as they lie in a file's buffer: x, y, z floats at offsets in records of `step` bytes.
struct RawPoints {
  const std::uint8_t* data = nullptr;
  std::int64_t count = 0;
  std::size_t step = 0;
  std::size_t offset[3] = {0, 0, 0};
};

struct Box3 {
  double lo[3] = {-1e6, -1e6, -1e6};
  double hi[3] = {1e6, 1e6, 1e6};
};

struct VoxelCloud {
  double leaf = 0.1;
  double origin[3] = {0, 0, 0};       // world position of voxel index 0 on each axis
  std::vector<std::uint64_t> keys;    // sorted; (z << 42) | (y << 21) | x
  std::vector<ScanPoint> points;      // each voxel's centroid
  std::vector<std::uint32_t> counts;  // the raw points averaged into each voxel
};

struct ThinningCounts {
  std::int64_t non_finite = 0;
  std::int64_t out_of_range = 0;  // beyond the 21-bit key range round the centre, or |coordinate| > 1e7 m
  std::int64_t outside_crop = 0;
  std::int64_t kept = 0;          // raw points averaged into voxels
};

// Coordinates beyond this are not metres of a mine scan.
inline constexpr double kMaxCoordinate = 1e7;

// Throws EngineError(InvalidArgument) when most finite points are out of range (a cloud not
// in metres, or at 1e30).
VoxelCloud thin_to_voxels(const RawPoints& raw, double leaf, const Box3& crop, ThinningCounts* counts);

// Drops voxels with fewer than `needed` occupied voxels among their 26 neighbours; returns
// the raw points dropped. When more than `max_share` of the voxels would go, the points
// are sparser than the voxels, not outliers: nothing is dropped and -1 returned.
std::int64_t drop_isolated_voxels(VoxelCloud& cloud, int needed, double max_share = 0.5);

// Keeps the dense scan: cells of `cell` m holding points, joined to cells within `gap` m;
// the joined parts holding less than `min_share` of the raw points go (the largest always
// stays). Returns the raw points dropped; `dense` gets the box of what is kept.
std::int64_t drop_strays(VoxelCloud& cloud, double cell, double gap, double min_share, Box3* dense);

}  // namespace drift
