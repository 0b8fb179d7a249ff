#include "engine/cloud/voxel_thinning.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <string>
#include <unordered_map>

#include <boost/sort/spreadsort/integer_sort.hpp>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

constexpr int kBits = 21;
constexpr std::int64_t kSpan = std::int64_t{1} << kBits;
constexpr std::uint64_t kMask = static_cast<std::uint64_t>(kSpan - 1);

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(z) << (2 * kBits)) | (static_cast<std::uint64_t>(y) << kBits) | static_cast<std::uint64_t>(x);
}

void read_xyz(const RawPoints& raw, std::int64_t i, float v[3]) {
  const std::uint8_t* p = raw.data + i * static_cast<std::int64_t>(raw.step);
  for (int k = 0; k < 3; ++k) std::memcpy(&v[k], p + raw.offset[k], sizeof(float));
}

bool finite(const float v[3]) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

bool in_range(const float v[3]) {
  return std::abs(v[0]) <= kMaxCoordinate && std::abs(v[1]) <= kMaxCoordinate && std::abs(v[2]) <= kMaxCoordinate;
}

// Keeps the voxels marked in `keep`, in order; returns the raw points of those dropped.
std::int64_t keep_only(VoxelCloud& cloud, const std::vector<bool>& keep) {
  std::int64_t dropped = 0;
  std::size_t w = 0;
  for (std::size_t i = 0; i < cloud.keys.size(); ++i) {
    if (!keep[i]) {
      dropped += cloud.counts[i];
      continue;
    }
    cloud.keys[w] = cloud.keys[i];
    cloud.points[w] = cloud.points[i];
    cloud.counts[w] = cloud.counts[i];
    ++w;
  }
  cloud.keys.resize(w);
  cloud.points.resize(w);
  cloud.counts.resize(w);
  return dropped;
}

bool inside(const Box3& b, const float v[3]) {
  for (int k = 0; k < 3; ++k) {
    if (v[k] < b.lo[k] || v[k] > b.hi[k]) return false;
  }
  return true;
}

}  // namespace

bool PointsInMemory::next(RawPoints& chunk) {
  if (at_ >= raw_.count) return false;
  chunk = raw_;
  chunk.data = raw_.data + at_ * static_cast<std::int64_t>(raw_.step);
  chunk.count = std::min(chunk_, raw_.count - at_);
  at_ += chunk.count;
  return true;
}

namespace {

// Where in its voxel a point lies, in 1/256ths of the leaf (0.4 mm at 0.1 m), so a voxel's
// sums fit 32 bits for up to 2^24 points (255 x 2^24 < 2^32) and a voxel takes 24 bytes.
constexpr double kSteps = 256.0;
constexpr std::uint32_t kMostInVoxel = std::uint32_t{1} << 24;

// A voxel's points so far: where in the voxel they lie, summed, so chunks merge exactly, in
// any number.
struct SummedVoxel {
  std::uint64_t key;
  std::uint32_t sum[3];
  std::uint32_t n;
};

// Adds w's points to v's; a voxel holding more than kMostInVoxel points is refused.
void add_to(SummedVoxel& v, const SummedVoxel& w) {
  if (w.n > kMostInVoxel - v.n) {
    throw EngineError(ErrorCode::InvalidArgument, "more than " + std::to_string(kMostInVoxel) +
                                                      " points lie in one voxel: not a scan of a roadway (thin a scanner's standing returns first)");
  }
  for (int k = 0; k < 3; ++k) v.sum[k] += w.sum[k];
  v.n += w.n;
}

// A run of voxels sorted by key, one voxel an entry, in blocks: a merge frees each block of
// the old run once read, so the old run and the new are never both held whole.
using VoxelRun = std::deque<std::vector<SummedVoxel>>;

std::size_t run_size(const VoxelRun& run) {
  std::size_t n = 0;
  for (const auto& b : run) n += b.size();
  return n;
}

// The run so far and a chunk's sorted voxels, into one run of blocks of `block`; `run` is emptied.
VoxelRun merge_runs(VoxelRun& run, const std::vector<SummedVoxel>& fresh, std::size_t block) {
  VoxelRun out;
  std::size_t most = run_size(run) + fresh.size();  // voxels the merge may still put
  auto put = [&](const SummedVoxel& v) {
    if (out.empty() || out.back().size() == block) {
      out.emplace_back();
      out.back().reserve(std::min(block, most));  // a small cloud's run stays small
    }
    out.back().push_back(v);
    --most;
  };
  std::size_t i = 0, j = 0;  // i in run's front block
  while (!run.empty() || j < fresh.size()) {
    const bool from_run = !run.empty() && (j == fresh.size() || run.front()[i].key <= fresh[j].key);
    if (!from_run) {
      put(fresh[j++]);
      continue;
    }
    SummedVoxel v = run.front()[i];
    if (++i == run.front().size()) run.pop_front(), i = 0;
    if (j < fresh.size() && fresh[j].key == v.key) add_to(v, fresh[j++]);
    put(v);
  }
  return out;
}

}  // namespace

VoxelCloud thin_to_voxels(PointChunks& points, double leaf, const Box3& crop, ThinningCounts* counts,
                          const ThinningLimits& limits) {
  ThinningCounts c;
  VoxelCloud out;
  out.leaf = leaf;
  const std::int64_t total = points.count();
  std::int64_t read = 0;  // over both passes
  auto go_on = [&](const RawPoints& chunk) {
    read += chunk.count;
    return !limits.progress || limits.progress(0.5 * static_cast<double>(read) / static_cast<double>(std::max<std::int64_t>(1, total)));
  };
  auto stopped = [&] {
    c.stopped = true;
    if (counts) *counts = c;
    VoxelCloud none;
    none.leaf = leaf;
    return none;
  };
  // The first pass counts the finite points and those in range, and takes an even sample
  // for the centre: its median, so a few far points cannot move it.
  std::int64_t finite_n = 0, ranged = 0, seen = 0;
  std::vector<float> sample[3];
  const std::int64_t stride = std::max<std::int64_t>(1, total / 100000);
  RawPoints chunk;
  points.rewind();
  while (points.next(chunk)) {
    for (std::int64_t i = 0; i < chunk.count; ++i) {
      float v[3];
      read_xyz(chunk, i, v);
      if (!finite(v)) continue;
      ++finite_n;
      if (!in_range(v)) continue;
      ++ranged;
      if (!inside(crop, v)) continue;
      if (seen++ % stride == 0) {
        for (int k = 0; k < 3; ++k) sample[k].push_back(v[k]);
      }
    }
    if (!go_on(chunk)) return stopped();
  }
  c.non_finite = total - finite_n;
  if (finite_n > 0 && ranged * 2 < finite_n) {
    throw EngineError(ErrorCode::InvalidArgument, "most of the cloud's points lie beyond 1e7 m (" + std::to_string(finite_n - ranged) +
                                                      " of " + std::to_string(finite_n) +
                                                      "): it is not a scan in metres");
  }
  if (sample[0].empty()) {
    if (counts) *counts = c;
    return out;
  }
  for (int k = 0; k < 3; ++k) {
    auto mid = sample[k].begin() + static_cast<std::ptrdiff_t>(sample[k].size() / 2);
    std::nth_element(sample[k].begin(), mid, sample[k].end());
    // Keys run 2 .. 2^21 - 3, so a neighbour's key never wraps.
    out.origin[k] = std::floor(*mid / leaf) * leaf - static_cast<double>(kSpan / 2) * leaf;
  }
  // The second pass: each point as its voxel's key and where in the voxel it lies. A chunk's
  // keys are sorted and summed a voxel an entry, read in order (the raw points are never
  // gathered out of the file's order, a cache miss each), then merged into the run so far.
  struct Keyed {
    std::uint64_t key;
    std::uint8_t at[3];
  };
  std::vector<Keyed> keyed;
  std::vector<SummedVoxel> fresh;
  VoxelRun run;
  const double per_leaf = 1.0 / leaf;
  points.rewind();
  while (points.next(chunk)) {
    keyed.clear();
    keyed.reserve(static_cast<std::size_t>(std::min(chunk.count, seen)));
    for (std::int64_t i = 0; i < chunk.count; ++i) {
      float v[3];
      read_xyz(chunk, i, v);
      if (!finite(v)) continue;
      if (!in_range(v)) {
        ++c.out_of_range;
        continue;
      }
      if (!inside(crop, v)) {
        ++c.outside_crop;
        continue;
      }
      std::int64_t idx[3];
      std::uint8_t at[3];
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const double u = (v[k] - out.origin[k]) * per_leaf, whole = std::floor(u);
        idx[k] = static_cast<std::int64_t>(whole);
        at[k] = static_cast<std::uint8_t>(std::min(kSteps - 1.0, (u - whole) * kSteps));
        ok = ok && idx[k] >= 2 && idx[k] <= kSpan - 3;
      }
      if (!ok) {
        ++c.out_of_range;
        continue;
      }
      keyed.push_back({pack(idx[0], idx[1], idx[2]), {at[0], at[1], at[2]}});
    }
    c.kept += static_cast<std::int64_t>(keyed.size());
    // Boost's spreadsort (a radix and comparison hybrid, in place) for the 63-bit keys.
    boost::sort::spreadsort::integer_sort(keyed.begin(), keyed.end(), [](const Keyed& a, unsigned shift) { return a.key >> shift; },
                                          [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
    fresh.clear();
    for (const Keyed& k : keyed) {
      if (fresh.empty() || fresh.back().key != k.key) fresh.push_back({k.key, {0, 0, 0}, 0});
      add_to(fresh.back(), {k.key, {k.at[0], k.at[1], k.at[2]}, 1});
    }
    run = merge_runs(run, fresh, std::max<std::size_t>(1, limits.run_block));
    if (static_cast<std::int64_t>(run_size(run)) > limits.max_voxels) {
      throw EngineError(ErrorCode::TooLarge, "the cloud's points fill more than " + std::to_string(limits.max_voxels) +
                                                 " voxels, over the limit");
    }
    if (!go_on(chunk)) return stopped();
  }
  keyed = {};
  fresh = {};
  const std::size_t voxels = run_size(run);
  out.keys.reserve(voxels);
  out.points.reserve(voxels);
  out.counts.reserve(voxels);
  for (; !run.empty(); run.pop_front()) {  // each block freed once read
    for (const SummedVoxel& v : run.front()) {
      const double n = static_cast<double>(v.n);
      const std::uint64_t idx[3] = {v.key & kMask, (v.key >> kBits) & kMask, v.key >> (2 * kBits)};
      float centre[3];
      for (int k = 0; k < 3; ++k) {
        centre[k] = static_cast<float>(out.origin[k] + (static_cast<double>(idx[k]) + (static_cast<double>(v.sum[k]) / n + 0.5) / kSteps) * leaf);
      }
      out.keys.push_back(v.key);
      out.points.push_back({centre[0], centre[1], centre[2]});
      out.counts.push_back(v.n);
    }
  }
  if (counts) *counts = c;
  return out;
}

std::int64_t drop_isolated_voxels(VoxelCloud& cloud, int needed, double max_share) {
  if (needed <= 0 || cloud.keys.empty()) return 0;
  const std::size_t n = cloud.keys.size();
  // Nine rows of neighbours (dy, dz); in each, the voxels x - 1 .. x + 1. The keys are
  // sorted, so each row's window only moves forward: one cursor a row, linear time.
  std::int64_t row_offset[9];
  int r = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) row_offset[r++] = (static_cast<std::int64_t>(dz) << (2 * kBits)) + (static_cast<std::int64_t>(dy) << kBits);
  }
  std::size_t cursor[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<bool> keep(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const auto key = static_cast<std::int64_t>(cloud.keys[i]);
    int found = 0;
    for (int row = 0; row < 9; ++row) {
      const std::uint64_t lo = static_cast<std::uint64_t>(key + row_offset[row] - 1), hi = lo + 2;
      std::size_t& at = cursor[row];
      while (at < n && cloud.keys[at] < lo) ++at;
      for (std::size_t k = at; k < n && cloud.keys[k] <= hi; ++k) found += k != i;
    }
    keep[i] = found >= needed;
  }
  const auto kept = static_cast<double>(std::count(keep.begin(), keep.end(), true));
  if (static_cast<double>(n) - kept > max_share * static_cast<double>(n)) return -1;
  return keep_only(cloud, keep);
}

std::int64_t drop_strays(VoxelCloud& cloud, double cell, double gap, double min_share, Box3* dense) {
  const std::size_t n = cloud.keys.size();
  if (n == 0) return 0;
  const auto f = static_cast<std::uint64_t>(std::max(1.0, std::round(cell / cloud.leaf)));
  auto coarse = [&](std::uint64_t key) {
    return pack(static_cast<std::int64_t>((key & kMask) / f), static_cast<std::int64_t>(((key >> kBits) & kMask) / f),
                static_cast<std::int64_t>((key >> (2 * kBits)) / f));
  };
  struct Cell {
    std::int64_t points = 0;
    int part = -1;
  };
  std::unordered_map<std::uint64_t, Cell> cells;
  cells.reserve(n / 8 + 16);
  std::int64_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    cells[coarse(cloud.keys[i])].points += cloud.counts[i];
    total += cloud.counts[i];
  }
  // Join cells within `gap`: a breadth-first walk over the occupied cells.
  const int reach = std::max(1, static_cast<int>(std::ceil(gap / (static_cast<double>(f) * cloud.leaf))));
  std::vector<std::int64_t> part_points;
  std::vector<std::uint64_t> queue;
  for (auto& [key, c] : cells) {
    if (c.part >= 0) continue;
    const int part = static_cast<int>(part_points.size());
    part_points.push_back(0);
    c.part = part;
    queue.assign(1, key);
    while (!queue.empty()) {
      const std::uint64_t k = queue.back();
      queue.pop_back();
      part_points[part] += cells[k].points;
      const auto x = static_cast<std::int64_t>(k & kMask), y = static_cast<std::int64_t>((k >> kBits) & kMask),
                 z = static_cast<std::int64_t>(k >> (2 * kBits));
      for (int dz = -reach; dz <= reach; ++dz) {
        for (int dy = -reach; dy <= reach; ++dy) {
          for (int dx = -reach; dx <= reach; ++dx) {
            if (x + dx < 0 || y + dy < 0 || z + dz < 0) continue;
            const auto it = cells.find(pack(x + dx, y + dy, z + dz));
            if (it == cells.end() || it->second.part >= 0) continue;
            it->second.part = part;
            queue.push_back(it->first);
          }
        }
      }
    }
  }
  const auto largest = static_cast<int>(std::max_element(part_points.begin(), part_points.end()) - part_points.begin());
  std::vector<bool> kept_part(part_points.size());
  for (std::size_t p = 0; p < part_points.size(); ++p) {
    kept_part[p] = static_cast<int>(p) == largest || static_cast<double>(part_points[p]) >= min_share * static_cast<double>(total);
  }
  std::vector<bool> keep(n);
  for (std::size_t i = 0; i < n; ++i) keep[i] = kept_part[static_cast<std::size_t>(cells[coarse(cloud.keys[i])].part)];
  const std::int64_t dropped = keep_only(cloud, keep);
  Box3 box;
  for (int k = 0; k < 3; ++k) box.lo[k] = 1e300, box.hi[k] = -1e300;
  for (const ScanPoint& q : cloud.points) {
    const double v[3] = {q.x, q.y, q.z};
    for (int k = 0; k < 3; ++k) box.lo[k] = std::min(box.lo[k], v[k]), box.hi[k] = std::max(box.hi[k], v[k]);
  }
  if (dense) *dense = box;
  return dropped;
}

}  // namespace drift
