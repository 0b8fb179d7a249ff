#pragma once
// Voxel thinning that cannot overflow, and the removal of what is not the dense scan.
//
// Points are keyed by their voxel, 21 bits an axis around the scan's centre, sorted and
// averaged: memory follows the points, never the extent (1 km x 1 km x 200 m at 0.1 m is
// 2e11 voxels, almost all empty). The points come in chunks, each thinned and merged into
// the voxels so far, so a scan of 100 M points is never held at once. Then the isolated
// voxels go (a radius outlier removal with the radius one voxel), and the stray returns far
// from the dense scan: coarse cells joined across small gaps, and the parts holding a tiny
// share of the points dropped.
#include <cstddef>
#include <cstdint>
#include <functional>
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

// A cloud's points a chunk at a time, as often as asked from the start.
class PointChunks {
 public:
  virtual ~PointChunks() = default;
  virtual std::int64_t count() const = 0;  // all the points, over the chunks
  virtual void rewind() = 0;
  // The next chunk, valid until the next call; false after the last.
  virtual bool next(RawPoints& chunk) = 0;
};

// Points in memory, in chunks of `chunk` points.
class PointsInMemory : public PointChunks {
 public:
  explicit PointsInMemory(const RawPoints& raw, std::int64_t chunk = INT64_MAX) : raw_(raw), chunk_(chunk) {}
  std::int64_t count() const override { return raw_.count; }
  void rewind() override { at_ = 0; }
  bool next(RawPoints& chunk) override;

 private:
  RawPoints raw_;
  std::int64_t chunk_;
  std::int64_t at_ = 0;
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
  bool stopped = false;           // `progress` said stop: the voxels are empty
};

struct ThinningLimits {
  std::int64_t max_voxels = INT64_MAX;  // TooLarge past this
  // Voxels a block of the run the chunks merge into (a block is freed once merged on): the
  // default's 40 MB is past glibc's largest mmap threshold, so a freed block goes back.
  std::size_t run_block = std::size_t{1} << 20;
  // After each chunk of each of the two passes, the fraction done; false stops.
  std::function<bool(double)> progress;
};

// Coordinates beyond this are not metres of a mine scan.
inline constexpr double kMaxCoordinate = 1e7;

// Two passes over the chunks: the first counts and takes the centre, the second keys the
// points. Throws EngineError(InvalidArgument) when most finite points are out of range (a
// cloud not in metres, or at 1e30), TooLarge past the voxel limit.
VoxelCloud thin_to_voxels(PointChunks& points, double leaf, const Box3& crop, ThinningCounts* counts,
                          const ThinningLimits& limits = {});
inline VoxelCloud thin_to_voxels(const RawPoints& raw, double leaf, const Box3& crop, ThinningCounts* counts) {
  PointsInMemory points(raw);
  return thin_to_voxels(points, leaf, crop, counts);
}

// Drops voxels with fewer than `needed` occupied voxels among their 26 neighbours; returns
// the raw points dropped. When more than `max_share` of the voxels would go, the points
// are sparser than the voxels, not outliers: nothing is dropped and -1 returned.
std::int64_t drop_isolated_voxels(VoxelCloud& cloud, int needed, double max_share = 0.5);

// Keeps the dense scan: cells of `cell` m holding points, joined to cells within `gap` m;
// the joined parts holding less than `min_share` of the raw points go (the largest always
// stays). Returns the raw points dropped; `dense` gets the box of what is kept.
std::int64_t drop_strays(VoxelCloud& cloud, double cell, double gap, double min_share, Box3* dense);

}  // namespace drift
