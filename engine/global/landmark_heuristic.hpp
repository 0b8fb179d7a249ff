#pragma once
// LandmarkHeuristic: lower bounds on the improved A*'s route cost from a few landmarks
// (ALT: Goldberg and Harrelson, "Computing the Shortest Path: A* Search Meets Graph
// Theory", SODA 2005). With d(L, n) the cost from landmark L to every cell, the triangle
// inequality gives d(n, goal) >= |d(L, goal) - d(L, n)|, and the largest over the
// landmarks is an admissible, consistent heuristic. Along a roadway that winds away from
// the goal it is close to the route's cost where the straight-line one is not, so A*
// expands about the route's cells instead of the whole roadway behind it.
//
// The costs are the width term's (WidthTerm::InCost with the lambda given) over the
// traversable cells, 8-connected, without the corner rule or the heading masks: every step
// A* may take exists here at the same cost, so the bounds hold for a search on that grid
// and penalty with that lambda or a larger one. Landmarks are chosen farthest first in the
// largest connected part; cells outside it get no bound (the straight-line one stands).
// Immutable once built; one serves any number of searches at once.
#include <cstdint>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/global/search_params.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

struct LandmarkParams {
  int landmarks = 4;                    // 1-8; each costs 4 bytes a traversable cell
  double lambda = kDefaultWidthLambda;  // the width term's weight the costs carry
  void validate() const;                // throws EngineError(InvalidArgument)
};

class LandmarkHeuristic {
 public:
  static constexpr int kMaxLandmarks = 8;
  // traversable: the cells the robot's centre may take (PlanningMap::traversable); penalty:
  // its width penalty (PlanningMap::penalty), or null for none (then lambda is taken as 0).
  // It keeps a pointer to traversable, to tell the grid it serves.
  LandmarkHeuristic(const OccupancyGrid& traversable, const TiledField<std::uint16_t>* penalty, const LandmarkParams& params = {});
  LandmarkHeuristic(const OccupancyGrid&&, const TiledField<std::uint16_t>*, const LandmarkParams& = {}) = delete;

  // Whether it was built on this grid (the same object), and whether its bounds hold for a
  // search with these parameters there.
  bool built_for(const OccupancyGrid& grid) const { return &grid == grid_; }
  bool serves(const SearchParams& params) const;

  // The goal's costs from each landmark, taken once a search.
  struct Goal {
    float cost[kMaxLandmarks] = {};
    bool known = false;  // the goal lies in the landmarks' part
  };
  Goal goal(Cell c) const;
  // A lower bound on the cost from c to the goal [m]; 0 when nothing is known.
  double bound(const Goal& goal, int x, int y) const {
    if (!goal.known) return 0.0;
    const std::int64_t r = rank(static_cast<std::int64_t>(y) * width_ + x);
    if (r < 0) return 0.0;
    const float* d = &cost_[static_cast<std::size_t>(r) * count_];
    double best = 0.0;
    for (int k = 0; k < count_; ++k) {
      const double g = goal.cost[k], n = d[k];
      // Each cost was rounded to single precision, by at most 2^-24 of itself: the bound is
      // taken that much lower, so rounding never lifts it over the true cost.
      const double v = (g > n ? g - n : n - g) - (g + n) * 0x1p-23;
      best = v > best ? v : best;
    }
    return best;
  }

  const std::vector<Cell>& landmarks() const { return landmarks_; }
  std::int64_t cells() const { return cells_; }  // traversable cells in the landmarks' part

 private:
  // The cell's place among the landmarks' part, or -1 outside it.
  std::int64_t rank(std::int64_t i) const {
    const std::uint64_t word = in_part_[static_cast<std::size_t>(i >> 6)];
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    if (!(word & bit)) return -1;
    return rank_[static_cast<std::size_t>(i >> 6)] + __builtin_popcountll(word & (bit - 1));
  }

  const OccupancyGrid* grid_;
  double lambda_ = 0.0;
  int width_ = 0;
  int count_ = 0;
  std::int64_t cells_ = 0;
  std::vector<std::uint64_t> in_part_;  // a bit per cell of the grid
  std::vector<std::uint32_t> rank_;     // part cells before each word
  std::vector<float> cost_;             // count_ per part cell, landmark-minor [m]
  std::vector<Cell> landmarks_;
};

}  // namespace drift
