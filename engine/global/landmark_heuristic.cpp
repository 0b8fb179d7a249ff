#include "engine/global/landmark_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/engine_error.hpp"
#include "engine/global/width_penalty.hpp"
#include "engine/grid/grid_directions.hpp"

namespace drift {

void LandmarkParams::validate() const {
  if (landmarks < 1 || landmarks > LandmarkHeuristic::kMaxLandmarks) {
    throw EngineError(ErrorCode::InvalidArgument, "landmarks must be 1-8");
  }
  if (!std::isfinite(lambda) || lambda < 0.0) throw EngineError(ErrorCode::InvalidArgument, "landmark lambda must be >= 0");
}

namespace {

bool bit(const std::vector<std::uint64_t>& bits, std::int64_t i) {
  return (bits[static_cast<std::size_t>(i >> 6)] >> (i & 63)) & 1u;
}
void set_bit(std::vector<std::uint64_t>& bits, std::int64_t i) {
  bits[static_cast<std::size_t>(i >> 6)] |= std::uint64_t{1} << (i & 63);
}

// The 8-connected part of the free cells holding `seed`, marked in `mark`, in which every
// cell that is not free is marked already; its size.
std::int64_t spread(const OccupancyGrid& grid, std::int64_t seed, std::vector<std::uint64_t>& mark,
                    std::vector<std::uint32_t>& queue) {
  const int w = grid.width(), h = grid.height();
  queue.clear();
  queue.push_back(static_cast<std::uint32_t>(seed));
  set_bit(mark, seed);
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const std::int64_t i = queue[k];
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    for (int d = 0; d < 8; ++d) {
      const int nx = x + kGridDx[d], ny = y + kGridDy[d];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const std::int64_t j = static_cast<std::int64_t>(ny) * w + nx;
      if (bit(mark, j)) continue;
      set_bit(mark, j);
      queue.push_back(static_cast<std::uint32_t>(j));
    }
  }
  return static_cast<std::int64_t>(queue.size());
}

}  // namespace

LandmarkHeuristic::LandmarkHeuristic(const OccupancyGrid& grid, const TiledField<std::uint16_t>* penalty, const LandmarkParams& params)
    : grid_(&grid), lambda_(penalty ? params.lambda : 0.0), width_(grid.width()) {
  params.validate();
  if (penalty && !penalty->matches(grid.width(), grid.height())) {
    throw EngineError(ErrorCode::InvalidArgument, "landmarks: the width penalty does not match the grid");
  }
  if (grid.cell_count() >= (std::int64_t{1} << 32)) throw EngineError(ErrorCode::TooLarge, "landmarks index cells with 32 bits");
  const std::size_t words = static_cast<std::size_t>((grid.cell_count() + 63) / 64);

  // The largest part: a spread from each free cell not reached yet, the cells of the largest
  // so far kept.
  std::vector<std::uint64_t> seen(words, 0);
  std::vector<CellState> row(static_cast<std::size_t>(grid.width()));
  for (int y = 0; y < grid.height(); ++y) {
    grid.copy_row(y, 0, grid.width(), row.data());
    for (int x = 0; x < grid.width(); ++x) {
      if (row[static_cast<std::size_t>(x)] != CellState::Free) set_bit(seen, grid.index({x, y}));
    }
  }
  row = {};
  std::vector<std::uint32_t> queue, largest;
  for (std::int64_t i = 0; i < grid.cell_count(); ++i) {
    if ((i & 63) == 0 && seen[static_cast<std::size_t>(i >> 6)] == ~std::uint64_t{0}) {
      i += 63;  // 64 cells of rock, or reached
      continue;
    }
    if (bit(seen, i)) continue;
    if (spread(grid, i, seen, queue) > static_cast<std::int64_t>(largest.size())) largest.swap(queue);
  }
  seen = {};
  queue = {};
  in_part_.assign(words, 0);
  rank_.assign(words, 0);
  if (largest.empty()) return;  // no free cell: no bounds
  for (const std::uint32_t i : largest) set_bit(in_part_, i);
  largest = {};
  std::uint32_t before = 0;
  for (std::size_t k = 0; k < words; ++k) {
    rank_[k] = before;
    before += static_cast<std::uint32_t>(__builtin_popcountll(in_part_[k]));
  }
  cells_ = before;
  count_ = params.landmarks;
  cost_.assign(static_cast<std::size_t>(cells_) * count_, 0.0f);

  // Dijkstra from a landmark over the part; costs as A*'s steps with the width term in g. Its
  // queue is buckets one orthogonal step wide (Dial's): no step costs less, so a cell's cost
  // is final once its bucket comes round, and the buckets need no order within. A ring of
  // them covers the costliest step.
  const int w = grid.width(), h = grid.height();
  const double res = grid.resolution();
  const double step[8] = {res, res, res, res, res * std::numbers::sqrt2, res * std::numbers::sqrt2,
                          res * std::numbers::sqrt2, res * std::numbers::sqrt2};
  double max_penalty = 0.0;
  if (penalty) max_penalty = penalty_of(penalty->largest());
  const double bucket_m = res * (1.0 - 1e-9);  // a hair under the cheapest step, for rounding
  const auto ring = static_cast<std::size_t>(std::ceil(width_step_cost(step[4], static_cast<float>(max_penalty),
                                                                       static_cast<float>(max_penalty), lambda_) / bucket_m)) + 2;
  std::vector<std::vector<std::uint32_t>> buckets(ring);
  std::vector<double> dist(static_cast<std::size_t>(cells_));
  auto costs_from = [&](std::int64_t source) {
    std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
    dist[static_cast<std::size_t>(rank(source))] = 0.0;
    buckets[0].push_back(static_cast<std::uint32_t>(source));
    std::int64_t queued = 1;
    for (std::size_t b = 0; queued > 0; ++b) {
      std::vector<std::uint32_t>& here = buckets[b % ring];
      // Cells put here with more and bettered since were taken from an earlier bucket.
      for (std::size_t k = 0; k < here.size(); ++k) {
        const std::uint32_t i = here[k];
        const double d = dist[static_cast<std::size_t>(rank(i))];
        if (static_cast<std::size_t>(d / bucket_m) != b) continue;
        const int x = static_cast<int>(i % static_cast<std::uint32_t>(w)), y = static_cast<int>(i / static_cast<std::uint32_t>(w));
        const float pi = penalty ? penalty_of(penalty->at({x, y})) : 0.0f;
        for (int s = 0; s < 8; ++s) {
          const int nx = x + kGridDx[s], ny = y + kGridDy[s];
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::int64_t j = static_cast<std::int64_t>(ny) * w + nx;
          const std::int64_t rj = rank(j);
          if (rj < 0) continue;
          const double c = d + width_step_cost(step[s], pi, penalty ? penalty_of(penalty->at({nx, ny})) : 0.0f, lambda_);
          if (c < dist[static_cast<std::size_t>(rj)]) {
            dist[static_cast<std::size_t>(rj)] = c;
            buckets[static_cast<std::size_t>(c / bucket_m) % ring].push_back(static_cast<std::uint32_t>(j));
            ++queued;
          }
        }
      }
      queued -= static_cast<std::int64_t>(here.size());
      here.clear();
    }
  };

  // Farthest first: the first landmark is the part's cell farthest west (then south), each
  // next the cell whose cost from the nearest landmark so far is largest.
  std::int64_t next = -1;
  for (int x = 0; x < w && next < 0; ++x) {
    for (int y = 0; y < h; ++y) {
      const std::int64_t i = static_cast<std::int64_t>(y) * w + x;
      if (rank(i) >= 0) {
        next = i;
        break;
      }
    }
  }
  for (int l = 0; l < count_; ++l) {
    landmarks_.push_back(grid.cell_of_index(next));
    costs_from(next);
    std::size_t far = 0;
    float farthest = -1.0f;  // the cost from the nearest landmark so far, at `far`
    for (std::size_t r = 0; r < dist.size(); ++r) {
      float* costs = &cost_[r * count_];
      costs[l] = static_cast<float>(dist[r]);
      const float nearest = *std::min_element(costs, costs + l + 1);
      if (nearest > farthest) far = r, farthest = nearest;
    }
    if (l + 1 == count_) break;
    // The grid cell of part rank `far`: the word holding it, then the bit.
    const auto word = static_cast<std::size_t>(std::upper_bound(rank_.begin(), rank_.end(), static_cast<std::uint32_t>(far)) - rank_.begin()) - 1;
    std::uint64_t bits = in_part_[word];
    for (std::uint32_t skip = static_cast<std::uint32_t>(far) - rank_[word]; skip > 0; --skip) bits &= bits - 1;
    next = static_cast<std::int64_t>(word) * 64 + __builtin_ctzll(bits);
  }
}

bool LandmarkHeuristic::serves(const SearchParams& params) const {
  if (count_ == 0) return false;
  if (params.width_term == WidthTerm::InHeuristic) return false;  // the paper's h is its own
  const double lambda = params.width_term == WidthTerm::InCost ? params.lambda : 0.0;
  return lambda >= lambda_;
}

LandmarkHeuristic::Goal LandmarkHeuristic::goal(Cell c) const {
  Goal g;
  if (!grid_->contains(c)) return g;
  const std::int64_t r = rank(grid_->index(c));
  if (r < 0) return g;
  for (int k = 0; k < count_; ++k) g.cost[k] = cost_[static_cast<std::size_t>(r) * count_ + static_cast<std::size_t>(k)];
  g.known = true;
  return g;
}

}  // namespace drift
