#pragma once
// The roadway graph's raw material: the free space's skeleton as pixels with their 8
// neighbours, made one pixel thick everywhere and pruned of spurs and specks.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

using SkeletonIndex = std::ptrdiff_t;

// The skeleton as pixels with their 8 neighbours in circular order (north first).
class Skeleton {
 public:
  // The free space's skeleton (free_space_skeleton.hpp) and the clearance along it; the
  // field must outlive the skeleton.
  Skeleton(const OccupancyGrid& grid, const DistanceField& clearance);

  bool on(SkeletonIndex i) const { return on_[static_cast<std::size_t>(i)] != 0; }
  void clear(SkeletonIndex i) { on_[static_cast<std::size_t>(i)] = 0; }
  std::size_t size() const { return on_.size(); }
  Cell cell(SkeletonIndex i) const { return {static_cast<int>(i % w_), static_cast<int>(i / w_)}; }
  SkeletonIndex index(Cell c) const { return static_cast<SkeletonIndex>(c.y) * w_ + c.x; }
  double clearance(SkeletonIndex i) const { return clearance_.at(cell(i)); }
  double resolution() const { return res_; }

  // The skeleton's neighbours of i, in circular order; -1 where there is none.
  std::array<SkeletonIndex, 8> around(SkeletonIndex i) const {
    static constexpr std::array<int, 8> dx{0, 1, 1, 1, 0, -1, -1, -1}, dy{-1, -1, 0, 1, 1, 1, 0, -1};
    const Cell c = cell(i);
    std::array<SkeletonIndex, 8> out;
    for (int k = 0; k < 8; ++k) {
      const int x = c.x + dx[k], y = c.y + dy[k];
      const bool inside = x >= 0 && y >= 0 && x < w_ && y < h_;
      out[k] = inside && on(static_cast<SkeletonIndex>(y) * w_ + x) ? static_cast<SkeletonIndex>(y) * w_ + x : -1;
    }
    return out;
  }
  static bool orthogonal(int k) { return k % 2 == 0; }
  // Runs of skeleton neighbours around i: 1 at an end, 2 along a line, 3 or more at a junction.
  int crossings(SkeletonIndex i) const {
    const auto n = around(i);
    int runs = 0;
    for (int k = 0; k < 8; ++k) runs += n[k] < 0 && n[(k + 1) % 8] >= 0;
    return runs;
  }
  bool branches(SkeletonIndex i) const { return crossings(i) >= 3; }  // three branches meet here
  // Whether i can go without splitting its neighbours (they form one 8-connected piece) and
  // is no end.
  bool redundant(SkeletonIndex i) const;
  double step_m(SkeletonIndex a, SkeletonIndex b) const {
    const Cell p = cell(a), q = cell(b);
    return (p.x != q.x && p.y != q.y ? std::sqrt(2.0) : 1.0) * res_;
  }

 private:
  int w_, h_;
  double res_;
  std::vector<std::uint8_t> on_;
  const TiledField<float>& clearance_;
};

// The next pixel of a walk from `cur`: orthogonal neighbours before diagonal ones, none that
// `taken` refuses; -1 when there is none.
template <class Taken>
SkeletonIndex next_pixel(const Skeleton& s, SkeletonIndex cur, Taken taken) {
  const auto n = s.around(cur);
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < 8; ++k) {
      if (n[k] >= 0 && Skeleton::orthogonal(k) == (pass == 0) && !taken(n[k])) return n[k];
    }
  }
  return -1;
}

// Zhang-Suen leaves staircase corners and small blobs two pixels thick, where walks go
// astray and junctions hide: removes them (the topology is kept).
void make_minimal(Skeleton& s);
// Removes spurs (a branch no longer than the junction's clearance less the tip's, plus
// spur_share times the junction's clearance) and pieces with no junction shorter than
// min_piece_m [m], until none is left.
void prune(Skeleton& s, double spur_share, double min_piece_m);

}  // namespace drift
