#include "engine/grid/skeleton_pixels.hpp"

#include <unordered_map>

#include "engine/grid/free_space_skeleton.hpp"

namespace drift {

Skeleton::Skeleton(const OccupancyGrid& grid, const DistanceField& clearance)
    : w_(grid.width()), h_(grid.height()), res_(grid.resolution()), on_(free_space_skeleton(grid)),
      clearance_(clearance.values()) {}

bool Skeleton::redundant(SkeletonIndex i) const {
  const auto n = around(i);
  std::array<int, 8> piece;
  int count = 0;
  for (int k = 0; k < 8; ++k) {
    piece[k] = k;
    count += n[k] >= 0;
  }
  if (count < 2) return false;
  auto root = [&](int k) {
    while (piece[k] != k) k = piece[k];
    return k;
  };
  for (int k = 0; k < 8; ++k) {
    if (n[k] < 0) continue;
    // Ring neighbours touch; so do two orthogonal ones with a diagonal between them.
    for (const int j : {(k + 1) % 8, orthogonal(k) ? (k + 2) % 8 : -1}) {
      if (j >= 0 && n[j] >= 0) piece[root(j)] = root(k);
    }
  }
  int pieces = 0;
  for (int k = 0; k < 8; ++k) pieces += n[k] >= 0 && root(k) == k;
  return pieces == 1;
}

// Zhang-Suen leaves staircase corners and small blobs two pixels thick, where walks go
// astray and junctions hide: remove, one at a time, every pixel that is no end and whose
// neighbours stay one piece without it, until none is left. The topology is kept.
void make_minimal(Skeleton& s) {
  for (bool removed = true; removed;) {
    removed = false;
    for (SkeletonIndex i = 0; i < static_cast<SkeletonIndex>(s.size()); ++i) {
      if (s.on(i) && s.redundant(i)) {
        s.clear(i);
        removed = true;
      }
    }
  }
}

// Removes spurs (branches from the centre line into a bump of the wall) and specks, until
// none is left: a removed spur can leave its junction a plain line with another spur.
void prune(Skeleton& s, double spur_share, double min_piece_m) {
  // The walk each pixel was last met in: the walks keep to the ends' chains (4 bytes a
  // cell were 0.8 GB at 200 M cells).
  std::unordered_map<SkeletonIndex, int> stamp;
  auto in_walk = [&](SkeletonIndex n, int walk) {
    const auto it = stamp.find(n);
    return it != stamp.end() && it->second == walk;
  };
  int walk = 0;
  for (int round = 0; round < 16; ++round) {
    bool changed = false;
    for (SkeletonIndex e = 0; e < static_cast<SkeletonIndex>(s.size()); ++e) {
      if (!s.on(e)) continue;
      const int runs = s.crossings(e);
      if (runs == 0) {  // a lone pixel
        s.clear(e);
        changed = true;
        continue;
      }
      if (runs != 1) continue;
      ++walk;
      std::vector<SkeletonIndex> path{e};
      stamp[e] = walk;
      double length = 0;
      SkeletonIndex junction = -1;
      for (SkeletonIndex cur = e;;) {
        const SkeletonIndex next = next_pixel(s, cur, [&](SkeletonIndex n) { return in_walk(n, walk); });
        if (next < 0) break;  // the other end of a piece with no junction
        length += s.step_m(cur, next);
        if (s.branches(next)) {
          junction = next;
          break;
        }
        stamp[next] = walk;
        path.push_back(next);
        cur = next;
      }
      const bool spur = junction >= 0 && length <= s.clearance(junction) - s.clearance(e) + spur_share * s.clearance(junction);
      const bool speck = junction < 0 && length < min_piece_m;
      if (spur || speck) {
        for (const SkeletonIndex i : path) s.clear(i);
        changed = true;
      }
    }
    if (!changed) break;
  }
}

}  // namespace drift
