#include "engine/global/astar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/global/landmark_heuristic.hpp"
#include "engine/global/width_penalty.hpp"
#include "engine/grid/grid_directions.hpp"

namespace drift {

namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr std::uint8_t kNoParent = 255;
constexpr const int* kDx = kGridDx;
constexpr const int* kDy = kGridDy;
constexpr int kCheckEvery = 1024;  // expansions between cancel / clock checks
// The open list orders f in units of 2^-20 cell. Costs that are equal in exact arithmetic
// (1 + sqrt 2 + 1 against sqrt 2 + 2, say) then compare equal, which the tie-breaking and the
// equal-f stack rely on; a path can come out at most one unit longer than optimal, far
// below the 1e-4 the benchmarks resolve.
constexpr double kKeyUnitsPerCell = 1 << 20;

struct OctileH {
  double res;
  double operator()(int dx, int dy) const {
    const int mn = std::min(dx, dy);
    return res * (dx + dy + (kSqrt2 - 2.0) * mn);
  }
};
struct EuclideanH {
  double res;
  double operator()(int dx, int dy) const { return res * std::sqrt(double(dx) * dx + double(dy) * dy); }
};
struct ManhattanH {
  double res;
  double operator()(int dx, int dy) const { return res * (dx + dy); }
};
struct ChebyshevH {
  double res;
  double operator()(int dx, int dy) const { return res * std::max(dx, dy); }
};
// A second lower bound, taken when larger: none, or the landmarks'.
struct NoBound {
  double operator()(int, int) const { return 0.0; }
};
struct LandmarkBound {
  const LandmarkHeuristic* landmarks;
  LandmarkHeuristic::Goal goal;
  double operator()(int x, int y) const { return landmarks->bound(goal, x, y); }
};

}  // namespace

const char* to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::Found: return "found";
    case SearchStatus::NoPath: return "no_path";
    case SearchStatus::StartOutsideMap: return "start_outside_map";
    case SearchStatus::GoalOutsideMap: return "goal_outside_map";
    case SearchStatus::StartBlocked: return "start_blocked";
    case SearchStatus::GoalBlocked: return "goal_blocked";
    case SearchStatus::Cancelled: return "cancelled";
    case SearchStatus::LimitReached: return "limit_reached";
  }
  return "no_path";
}

AStar::AStar(const OccupancyGrid& grid, const TiledField<std::uint16_t>* penalty, const TiledField<std::uint8_t>* headings)
    : grid_(&grid), penalty_(penalty), headings_(headings), padded_width_(grid.width() + 2) {
  if (penalty && !penalty->matches(grid.width(), grid.height())) {
    throw EngineError(ErrorCode::InvalidArgument, "width penalty size does not match the grid");
  }
  if (headings && !headings->matches(grid.width(), grid.height())) {
    throw EngineError(ErrorCode::InvalidArgument, "heading masks do not match the grid");
  }
  const std::size_t n = static_cast<std::size_t>(padded_width_) * (grid.height() + 2);
  if (n >= (std::size_t{1} << 32)) {
    throw EngineError(ErrorCode::TooLarge, "A* indexes cells with 32 bits: the grid is too large");
  }
  nodes_ = LazyZeroArray<Node>(n);
}

// A node's passability and penalty, from the grid, the heading masks and the penalty field,
// the first time a search reaches it; the ring round the grid stays blocked.
inline AStar::Node& AStar::node(std::size_t p) {
  Node& n = nodes_[p];
  if (n.stamp == kFresh) [[unlikely]] {
    n.stamp = kInitialised;
    const int x = static_cast<int>(p % static_cast<std::size_t>(padded_width_)) - 1;
    const int y = static_cast<int>(p / static_cast<std::size_t>(padded_width_)) - 1;
    if (grid_->contains({x, y})) {
      n.passable = grid_->at({x, y}) == CellState::Free ? (headings_ ? headings_->at({x, y}) : std::uint8_t{0xFF}) : 0;
      if (penalty_) n.penalty = penalty_->at({x, y});
    }
  }
  return n;
}

std::size_t AStar::state_bytes() const { return nodes_.size() * sizeof(Node) + open_.bytes(); }

SearchResult AStar::search(Cell start, Cell goal, const SearchParams& params, SearchObserver* observer,
                           const CancelToken* cancel, const LandmarkHeuristic* landmarks) {
  return dispatch(start, goal, params, observer, cancel, nullptr, landmarks);
}

SearchResult AStar::search_within(const SearchRegion& region, Cell start, Cell goal, const SearchParams& params,
                                  SearchObserver* observer, const CancelToken* cancel, const LandmarkHeuristic* landmarks) {
  const int side = 1 << std::clamp(region.block_shift, 0, 16);
  const std::int64_t bx = (grid_->width() + side - 1) / side, by = (grid_->height() + side - 1) / side;
  if (region.block_shift < 0 || region.block_shift > 16 || region.blocks_x != bx ||
      static_cast<std::int64_t>(region.stamps.size()) != bx * by) {
    throw EngineError(ErrorCode::InvalidArgument, "a search region needs one stamp a block of the grid");
  }
  return dispatch(start, goal, params, observer, cancel, &region, landmarks);
}

SearchResult AStar::dispatch(Cell start, Cell goal, const SearchParams& params, SearchObserver* observer,
                             const CancelToken* cancel, const SearchRegion* region, const LandmarkHeuristic* landmarks) {
  params.validate();
  if (params.width_term != WidthTerm::Off && params.lambda > 0.0 && !penalty_) {
    throw EngineError(ErrorCode::InvalidArgument, "the width term needs a penalty field");
  }
  if (landmarks && !landmarks->built_for(*grid_)) {
    throw EngineError(ErrorCode::InvalidArgument, "the landmarks were built on another grid than the search's");
  }
  const bool bounded = landmarks && landmarks->serves(params);
  auto with = [&](auto h) {
    if (bounded) return run(start, goal, params, h, LandmarkBound{landmarks, landmarks->goal(goal)}, observer, cancel, region);
    return run(start, goal, params, h, NoBound{}, observer, cancel, region);
  };
  const double res = grid_->resolution();
  switch (params.heuristic) {
    case Heuristic::Octile: return with(OctileH{res});
    case Heuristic::Euclidean: return with(EuclideanH{res});
    case Heuristic::Manhattan: return with(ManhattanH{res});
    case Heuristic::Chebyshev: return with(ChebyshevH{res});
  }
  return {};
}

template <class HeuristicFn, class BoundFn>
SearchResult AStar::run(Cell start, Cell goal, const SearchParams& params, HeuristicFn h, BoundFn bound,
                        SearchObserver* observer, const CancelToken* cancel, const SearchRegion* region) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchResult result;
  auto finish = [&](SearchStatus status) {
    result.status = status;
    result.counters.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  if (!grid_->contains(start)) return finish(SearchStatus::StartOutsideMap);
  if (!grid_->contains(goal)) return finish(SearchStatus::GoalOutsideMap);
  if (!node(padded(start)).passable) return finish(SearchStatus::StartBlocked);
  if (!node(padded(goal)).passable) return finish(SearchStatus::GoalBlocked);
  if (cancel && cancel->cancelled()) return finish(SearchStatus::Cancelled);

  if (region && (!region->contains(start) || !region->contains(goal))) {
    return finish(SearchStatus::NoPath);
  }

  // A new generation invalidates every cell's state without touching it.
  if (generation_ >= 0x7ffffffc) {
    for (Node& n : nodes_) n.stamp = std::min(n.stamp, kInitialised);
    generation_ = 0;
  }
  ++generation_;
  const std::uint32_t seen = 2 * generation_;
  const std::uint32_t closed = seen + 1;

  const double res = grid_->resolution();
  const bool in_g = params.width_term == WidthTerm::InCost && params.lambda > 0.0;
  const bool in_h = params.width_term == WidthTerm::InHeuristic && params.lambda > 0.0;
  const double lambda = params.lambda;
  const double step_len[8] = {res, res, res, res, res * kSqrt2, res * kSqrt2, res * kSqrt2, res * kSqrt2};
  std::ptrdiff_t offset[8];
  for (int d = 0; d < 8; ++d) offset[d] = kDy[d] * static_cast<std::ptrdiff_t>(padded_width_) + kDx[d];

  const double weight = params.heuristic_weight;
  auto estimate = [&](int x, int y, std::size_t p) {
    double e = std::max(h(std::abs(x - goal.x), std::abs(y - goal.y)), bound(x, y));
    if (in_h) e += lambda * (nodes_[p].penalty * kPenaltyStep);
    return weight * e;
  };

  std::vector<Cell> opened_batch, closed_batch;
  const auto batch = static_cast<std::size_t>(params.batch_size);
  auto flush = [&] {
    observer->on_batch(opened_batch, closed_batch);
    opened_batch.clear();
    closed_batch.clear();
  };

  open_.reset(nodes_.size());
  const std::size_t ps = padded(start);
  const std::size_t pg = padded(goal);
  nodes_[ps].g = 0.0;
  nodes_[ps].parent = kNoParent;
  nodes_[ps].stamp = seen;
  const auto pw = static_cast<std::uint32_t>(padded_width_);
  const double key_scale = kKeyUnitsPerCell / res;
  auto key = [key_scale](double f) { return static_cast<std::int64_t>(f * key_scale + 0.5); };
  open_.push({key(estimate(start.x, start.y, ps)), 0.0f, static_cast<std::uint32_t>(ps)});
  result.counters.opened = 1;
  if (observer) opened_batch.push_back(start);

  SearchStatus status = SearchStatus::NoPath;
  while (!open_.empty()) {
    const std::size_t p = open_.pop().node;
    if (nodes_[p].stamp == closed) continue;  // a stale duplicate
    nodes_[p].stamp = closed;
    ++result.counters.closed;
    const int px = static_cast<int>(p % pw) - 1;
    const int py = static_cast<int>(p / pw) - 1;
    if (observer) {
      closed_batch.push_back({px, py});
      if (closed_batch.size() >= batch || opened_batch.size() >= batch) flush();
    }
    if (p == pg) {
      status = SearchStatus::Found;
      break;
    }
    if (params.max_expansions > 0 && result.counters.closed >= params.max_expansions) {
      status = SearchStatus::LimitReached;
      break;
    }
    if (result.counters.closed % kCheckEvery == 0) {
      if (cancel && cancel->cancelled()) {
        status = SearchStatus::Cancelled;
        break;
      }
      if (params.max_time_ms > 0.0 &&
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() >
              params.max_time_ms) {
        status = SearchStatus::LimitReached;
        break;
      }
    }
    const double gp = nodes_[p].g;
    for (int d = 0; d < 8; ++d) {
      const std::size_t q = p + offset[d];
      Node& nq = node(q);
      // The footprint must fit on q facing the step's heading.
      if (!((nq.passable >> d) & 1u) || nq.stamp == closed) continue;
      const int qx = px + kDx[d];
      const int qy = py + kDy[d];
      if (region && !region->contains({qx, qy})) continue;
      // paper 2.2: a diagonal step needs both orthogonal neighbours free.
      if (d >= 4 && params.corner_rule &&
          (!node(p + kDx[d]).passable || !node(p + offset[d] - kDx[d]).passable)) {
        continue;
      }
      const double gq =
          gp + (in_g ? width_step_cost(step_len[d], nodes_[p].penalty * kPenaltyStep, nq.penalty * kPenaltyStep, lambda)
                     : step_len[d]);
      if (nq.stamp == seen && gq >= nq.g) continue;
      nq.g = gq;
      nq.parent = static_cast<std::uint8_t>(d);
      const OpenList::Entry e{key(gq + estimate(qx, qy, q)), static_cast<float>(gq), static_cast<std::uint32_t>(q)};
      if (nq.stamp == seen) {
        open_.improve(e);
      } else {
        nq.stamp = seen;
        ++result.counters.opened;
        if (observer) opened_batch.push_back({qx, qy});
        open_.push(e);
      }
    }
  }
  if (observer) flush();

  if (status == SearchStatus::Found) {
    int orth = 0, diag = 0;
    Cell c = goal;
    for (std::size_t p = pg; nodes_[p].parent != kNoParent;) {
      result.path.push_back(c);
      const int d = nodes_[p].parent;
      (d < 4 ? orth : diag) += 1;
      c = {c.x - kDx[d], c.y - kDy[d]};
      p -= offset[d];
    }
    result.path.push_back(start);
    std::reverse(result.path.begin(), result.path.end());
    result.cost = nodes_[pg].g;
    result.length_m = res * (orth + kSqrt2 * diag);
  }
  return finish(status);
}

}  // namespace drift
