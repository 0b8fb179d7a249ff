#pragma once
// AStar: the improved A* of paper 2.1-2.3 on an 8-connected grid.
//
// Contract: the grid is the one the robot's centre moves on (the cells where its footprint
// fits at some heading); its free cells are passable, everything else blocked, and the map
// edge is a wall; with heading masks a step is allowed only where the footprint fits facing
// it. Steps cost 1 or sqrt 2 cells times the resolution. With an admissible heuristic
// and no width term the path is optimal. One AStar is reused across searches (its state is
// reset in O(1)); it is not thread-safe, use one per thread.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/core/cancel_token.hpp"
#include "engine/core/geometry.hpp"
#include "engine/core/lazy_zero_array.hpp"
#include "engine/core/tiled_field.hpp"
#include "engine/global/open_list.hpp"
#include "engine/global/search_observer.hpp"
#include "engine/global/search_params.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

enum class SearchStatus {
  Found,
  NoPath,
  StartOutsideMap,
  GoalOutsideMap,
  StartBlocked,
  GoalBlocked,
  Cancelled,
  LimitReached,
};
const char* to_string(SearchStatus s);

struct SearchCounters {
  std::int64_t opened = 0;  // nodes put on the open list ("search nodes")
  std::int64_t closed = 0;  // nodes expanded ("extended nodes")
  double time_ms = 0.0;
};

struct SearchResult {
  SearchStatus status = SearchStatus::NoPath;
  std::vector<Cell> path;  // start .. goal, empty unless Found
  double cost = 0.0;       // g(goal), including any width penalty in g [m]
  double length_m = 0.0;   // geometric length of the path [m]
  SearchCounters counters;
};

class LandmarkHeuristic;

// A set of the grid's cells, to keep a search in, by blocks of 2^block_shift cells a side:
// block (bx, by) is in it when the upper 16 bits of stamps[by * blocks_x + bx] are the mark
// (the lower 16 are the owner's). A spread that marks its blocks with a new mark each time
// makes a new set without clearing the old.
struct SearchRegion {
  static constexpr int kMarkShift = 16;
  static constexpr std::uint32_t kValueMask = 0xffff, kMaxMark = 0xffff;
  std::span<const std::uint32_t> stamps;
  std::uint32_t mark = 1;
  int block_shift = 0;  // 0: a block is a cell
  int blocks_x = 0;     // blocks a row: the grid's width over the block side, rounded up
  std::size_t block(Cell c) const {
    return static_cast<std::size_t>(c.y >> block_shift) * static_cast<std::size_t>(blocks_x) + static_cast<std::size_t>(c.x >> block_shift);
  }
  bool contains(Cell c) const { return (stamps[block(c)] >> kMarkShift) == mark; }
};

class AStar {
 public:
  // penalty: the width penalty P(n) for every cell of grid in steps of kPenaltyStep
  // (width_penalty.hpp), or null when no width term will be used. Throws EngineError if its
  // size does not match the grid.
  // headings: for every cell the heading mask of heading_masks.hpp (bit d: the footprint may
  // stand there facing step d); a step into a cell needs its heading's bit. Null: every
  // free cell at every heading.
  // The grid, penalty and headings are read as searches reach their cells: they must
  // outlive the AStar (a PlanningMap's do, as its RoutePlanner holds it).
  explicit AStar(const OccupancyGrid& grid, const TiledField<std::uint16_t>* penalty = nullptr,
                 const TiledField<std::uint8_t>* headings = nullptr);
  AStar(const OccupancyGrid&&, const TiledField<std::uint16_t>* = nullptr, const TiledField<std::uint8_t>* = nullptr) = delete;

  // landmarks: bounds built on this AStar's grid (throws EngineError otherwise), taken with
  // the heuristic (the larger of the two) when they hold for params; null for none.
  SearchResult search(Cell start, Cell goal, const SearchParams& params, SearchObserver* observer = nullptr,
                      const CancelToken* cancel = nullptr, const LandmarkHeuristic* landmarks = nullptr);
  // The same search kept inside `region`: cells outside it are blocked for this search only
  // (the corner rule still sees them as they are). NoPath when the start or the goal is
  // outside it. Throws EngineError when its stamps are not one a block of the grid.
  SearchResult search_within(const SearchRegion& region, Cell start, Cell goal, const SearchParams& params,
                             SearchObserver* observer = nullptr, const CancelToken* cancel = nullptr,
                             const LandmarkHeuristic* landmarks = nullptr);

  // Bytes of search state held now: the per-cell nodes and the open list.
  std::size_t state_bytes() const;

 private:
  template <class HeuristicFn, class BoundFn>
  SearchResult run(Cell start, Cell goal, const SearchParams& params, HeuristicFn h, BoundFn bound,
                   SearchObserver* observer, const CancelToken* cancel, const SearchRegion* region);
  SearchResult dispatch(Cell start, Cell goal, const SearchParams& params, SearchObserver* observer,
                        const CancelToken* cancel, const SearchRegion* region, const LandmarkHeuristic* landmarks);
  std::size_t padded(Cell c) const {
    return static_cast<std::size_t>(c.y + 1) * padded_width_ + static_cast<std::size_t>(c.x + 1);
  }

  // Everything a search touches for one cell, together in 16 bytes; all zero (kFresh) until
  // a search first reaches the cell, so the nodes cost memory only where searches have been.
  struct Node {
    double g;
    std::uint32_t stamp;     // 2*generation: seen, 2*generation+1: closed; older: untouched;
                             // kFresh: passable and penalty not read yet
    std::uint16_t penalty;   // P(n) in steps of kPenaltyStep
    std::uint8_t parent;     // direction of the step into the cell
    std::uint8_t passable;   // the heading mask: bit d set when entering by step d is allowed
  };

  static constexpr std::uint32_t kFresh = 0, kInitialised = 1;  // below every generation's stamps
  Node& node(std::size_t p);  // nodes_[p], its passability and penalty read on first use

  const OccupancyGrid* grid_;
  const TiledField<std::uint16_t>* penalty_;
  const TiledField<std::uint8_t>* headings_;
  int padded_width_;
  LazyZeroArray<Node> nodes_;  // padded by one blocked ring
  std::uint32_t generation_ = 0;
  OpenList open_;
};

}  // namespace drift
