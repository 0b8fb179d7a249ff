#include "engine/global/corridor_search.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <queue>
#include <string>

#include "engine/core/engine_error.hpp"
#include "engine/core/lazy_zero_array.hpp"
#include "engine/grid/grid_directions.hpp"

namespace drift {

void CorridorParams::validate() const {
  auto bad = [](const std::string& m) { throw EngineError(ErrorCode::InvalidArgument, m); };
  if (!(margin_m >= 0 && margin_m <= 100)) bad("corridor margin must be 0-100 m");
  if (max_widenings < 0 || max_widenings > 8) bad("corridor widenings must be 0-8");
  if (!(attach_m > 0 && attach_m <= 1000)) bad("corridor attach distance must be 0-1000 m");
  if (!(refine_weight >= 1 && refine_weight <= 2)) bad("corridor refine weight must be 1-2");
}

RoadwayIndex::RoadwayIndex(const RoadwayGraph& graph, const OccupancyGrid& grid) {
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const auto& cells = graph.edges[e].cells;
    for (std::size_t k = 0; k < cells.size(); ++k) owners_[grid.index(cells[k])] = {static_cast<int>(e), -1, static_cast<int>(k)};
  }
  for (std::size_t n = 0; n < graph.nodes.size(); ++n) owners_[grid.index(graph.nodes[n].cell)] = {-1, static_cast<int>(n), 0};
}

const RoadwayIndex::Owner* RoadwayIndex::find(std::int64_t cell) const {
  const auto it = owners_.find(cell);
  return it == owners_.end() ? nullptr : &it->second;
}

CorridorSearch::CorridorSearch(const OccupancyGrid& free_space, const DistanceField& clearance, const RoadwayGraph& graph,
                               const TiledField<std::uint16_t>* penalty, const LandmarkHeuristic* landmarks)
    : grid_(free_space),
      clearance_(clearance),
      graph_(graph),
      index_(graph, free_space),
      penalty_along_(graph.edges.size(), 0.0),
      landmarks_(landmarks),
      blocks_x_((free_space.width() + kBlock - 1) / kBlock),
      blocks_y_((free_space.height() + kBlock - 1) / kBlock),
      block_free_(static_cast<std::size_t>(blocks_x_) * static_cast<std::size_t>(blocks_y_), 0) {
  if (clearance.width() != free_space.width() || clearance.height() != free_space.height()) {
    throw EngineError(ErrorCode::InvalidArgument, "corridor search: the distance field is not the grid's size");
  }
  std::vector<CellState> row(static_cast<std::size_t>(free_space.width()));
  for (int y = 0; y < free_space.height(); ++y) {
    free_space.copy_row(y, 0, free_space.width(), row.data());
    std::uint8_t* blocks = block_free_.data() + static_cast<std::size_t>(y >> kBlockShift) * static_cast<std::size_t>(blocks_x_);
    for (int x = 0; x < free_space.width(); ++x) blocks[x >> kBlockShift] |= row[static_cast<std::size_t>(x)] == CellState::Free;
  }
  if (penalty && !penalty->matches(free_space.width(), free_space.height())) {
    throw EngineError(ErrorCode::InvalidArgument, "corridor search: the width penalty is not the grid's size");
  }
  if (!penalty) return;
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const auto& cells = graph.edges[e].cells;
    double sum = 0;
    for (const Cell c : cells) sum += penalty_of(penalty->at(c));
    // The mean along the centre line, over its length.
    if (!cells.empty()) penalty_along_[e] = sum / static_cast<double>(cells.size()) * graph.edges[e].length_m;
  }
}

namespace {

// A spread's budget per block, kept between searches on this thread and invalidated by a new
// generation instead of cleared: a search touches its corridor, not the whole map. 4 bytes a
// block of the last map this thread routed on, the generation over the budget, in pages
// taken only where corridors have been (LazyZeroArray; a map of another size replaces it).
struct Budgets {
  LazyZeroArray<std::uint32_t> slot;
  std::uint32_t generation = 0;
  void begin(std::size_t blocks) {
    if (slot.size() != blocks || generation == SearchRegion::kMaxMark) {
      slot = LazyZeroArray<std::uint32_t>(blocks);  // a new buffer: a smaller map frees the larger one
      generation = 0;
    }
    ++generation;
  }
  int get(std::size_t i) const {
    const std::uint32_t v = slot[i];
    return (v >> SearchRegion::kMarkShift) == generation ? static_cast<int>(v & SearchRegion::kValueMask) : -1;
  }
  void set(std::size_t i, int v) { slot[i] = (generation << SearchRegion::kMarkShift) | static_cast<std::uint32_t>(v); }
};
thread_local Budgets budgets;

}  // namespace

// The nearest skeleton cell through free space (breadth first, 8-connected).
CorridorSearch::Attachment CorridorSearch::attach(Cell c, double reach_m) const {
  Attachment a;
  if (!grid_.is_free(c)) return a;
  const int reach = static_cast<int>(std::ceil(reach_m / grid_.resolution()));
  std::unordered_map<std::int64_t, int> depth{{grid_.index(c), 0}};
  std::deque<Cell> todo{c};
  while (!todo.empty()) {
    const Cell at = todo.front();
    todo.pop_front();
    if (const RoadwayIndex::Owner* o = index_.find(grid_.index(at))) {
      a.found = true;
      a.edge = o->edge;
      a.node = o->node;
      if (o->edge >= 0) {
        const RoadwayEdge& e = graph_.edges[static_cast<std::size_t>(o->edge)];
        const double share = (o->position + 1.0) / (static_cast<double>(e.cells.size()) + 1.0);
        a.to_from_m = share * e.length_m;
        a.to_to_m = (1.0 - share) * e.length_m;
      }
      return a;
    }
    const int d = depth[grid_.index(at)];
    if (d >= reach) continue;
    for (int k = 0; k < 8; ++k) {
      const Cell n{at.x + kGridDx[k], at.y + kGridDy[k]};
      if (!grid_.is_free(n) || depth.count(grid_.index(n))) continue;
      depth[grid_.index(n)] = d + 1;
      todo.push_back(n);
    }
  }
  return a;
}

std::vector<RoadwayLeg> CorridorSearch::corridor_edges(const Attachment& a, const Attachment& b, double lambda,
                                                       const std::vector<std::uint8_t>& avoid, double* cost) const {
  auto weight = [&](int k) {
    return graph_.edges[static_cast<std::size_t>(k)].length_m + lambda * penalty_along_[static_cast<std::size_t>(k)];
  };
  auto share = [&](int k, double along_m) {
    const double len = graph_.edges[static_cast<std::size_t>(k)].length_m;
    return len > 0 ? weight(k) * along_m / len : 0.0;
  };
  const std::size_t n = graph_.nodes.size();
  const std::size_t target = n;  // the goal, reached from its edge's ends or its node
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n + 1, kInf);
  std::vector<int> via(n + 1, -1), prev(n + 1, -1);  // edge taken into a node, and the node before
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto relax = [&](std::size_t v, double d, int edge, int from) {
    if (d < dist[v]) {
      dist[v] = d;
      via[v] = edge;
      prev[v] = from;
      open.push({d, v});
    }
  };
  if (a.node >= 0) {
    relax(static_cast<std::size_t>(a.node), 0.0, -1, -1);
  } else {
    const RoadwayEdge& e = graph_.edges[static_cast<std::size_t>(a.edge)];
    relax(static_cast<std::size_t>(e.from), share(a.edge, a.to_from_m), a.edge, -1);
    relax(static_cast<std::size_t>(e.to), share(a.edge, a.to_to_m), a.edge, -1);
  }
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[v] || v == target) continue;
    if (b.node >= 0 && v == static_cast<std::size_t>(b.node)) relax(target, d, -1, static_cast<int>(v));
    for (const int k : graph_.nodes[v].edges) {
      const RoadwayEdge& e = graph_.edges[static_cast<std::size_t>(k)];
      if (k == b.edge) {
        relax(target, d + share(k, static_cast<std::size_t>(e.from) == v ? b.to_from_m : b.to_to_m), k, static_cast<int>(v));
      }
      if (avoid[static_cast<std::size_t>(k)]) continue;
      const std::size_t w = static_cast<std::size_t>(e.from) == v ? static_cast<std::size_t>(e.to) : static_cast<std::size_t>(e.from);
      relax(w, d + weight(k), k, static_cast<int>(v));
    }
  }
  // Both on one segment: along it may be the cheapest.
  if (a.edge >= 0 && a.edge == b.edge && share(a.edge, std::abs(a.to_from_m - b.to_from_m)) <= dist[target]) {
    *cost = share(a.edge, std::abs(a.to_from_m - b.to_from_m));
    return {{a.edge, std::abs(a.to_from_m - b.to_from_m)}};
  }
  *cost = dist[target];
  if (dist[target] == kInf) return {};
  std::vector<RoadwayLeg> legs;
  for (std::size_t v = target; v != static_cast<std::size_t>(-1);) {
    const int from = prev[v];
    const double before = from >= 0 ? dist[static_cast<std::size_t>(from)] : 0.0;
    if (via[v] >= 0) {
      const double w = weight(via[v]), len = graph_.edges[static_cast<std::size_t>(via[v])].length_m;
      legs.push_back({via[v], w > 0 ? (dist[v] - before) * len / w : 0.0});  // the cost back to metres
    }
    if (from < 0) break;
    v = static_cast<std::size_t>(from);
  }
  std::reverse(legs.begin(), legs.end());
  return legs;
}

SearchRegion CorridorSearch::region() const {
  return {std::span(budgets.slot.data(), budgets.slot.size()), budgets.generation, kBlockShift, blocks_x_};
}

// The blocks holding free cells within a roadway's reach (its clearance plus the margin) of
// the corridor's centre lines, its nodes, the start and the goal: a breadth-first spread
// whose budget falls by one a step, so a block keeps the most any seed leaves it. It spreads
// from one roadway's seeds at a time, which keeps its steps near one another in memory; a
// block that already holds as much stops the next spread, which gives the budgets of one
// spread from all the seeds at once.
std::size_t CorridorSearch::corridor_cells(const std::vector<RoadwayLeg>& legs, Cell start, Cell goal, double margin_m,
                                           bool with_neighbours) const {
  // Blocks, not cells: a spread over the cells of a 3.5 km corridor at 0.1 m (1.9 M) took
  // 45 ms, twice the search inside it. A block within a cell's reach of a seed is reached
  // in as many blocks, rounded up, so the blocks hold every cell the cells' spread would.
  const double block_m = grid_.resolution() * kBlock;
  const int bw = blocks_x_, bh = blocks_y_;
  budgets.begin(block_free_.size());
  std::size_t count = 0;  // blocks reached, each once
  std::vector<std::vector<std::int32_t>> buckets;  // block indices by budget
  auto seed = [&](Cell c, double reach_m) {
    if (!grid_.is_free(c)) return;
    const int b = std::min(30000, static_cast<int>(std::ceil(reach_m / block_m)));
    const std::size_t i = static_cast<std::size_t>(c.y >> kBlockShift) * static_cast<std::size_t>(bw) + static_cast<std::size_t>(c.x >> kBlockShift);
    const int was = budgets.get(i);
    if (was >= b) return;
    count += was < 0;
    budgets.set(i, b);
    if (buckets.size() <= static_cast<std::size_t>(b)) buckets.resize(static_cast<std::size_t>(b) + 1);
    buckets[static_cast<std::size_t>(b)].push_back(static_cast<std::int32_t>(i));
  };
  auto spread = [&] {
    for (std::size_t b = buckets.size(); b-- > 0;) {
      const int next = static_cast<int>(b) - 1;
      for (std::size_t k = 0; k < buckets[b].size(); ++k) {
        const auto i = static_cast<std::size_t>(buckets[b][k]);
        if (b == 0 || budgets.get(i) != static_cast<int>(b)) continue;  // reached with more since
        const int bx = static_cast<int>(i % static_cast<std::size_t>(bw)), by = static_cast<int>(i / static_cast<std::size_t>(bw));
        for (int d = 0; d < 8; ++d) {
          const int nx = bx + kGridDx[d], ny = by + kGridDy[d];
          if (nx < 0 || ny < 0 || nx >= bw || ny >= bh) continue;
          const std::size_t j = static_cast<std::size_t>(ny) * static_cast<std::size_t>(bw) + static_cast<std::size_t>(nx);
          if (!block_free_[j]) continue;
          const int was = budgets.get(j);
          if (was >= next) continue;
          count += was < 0;
          budgets.set(j, next);
          buckets[static_cast<std::size_t>(next)].push_back(static_cast<std::int32_t>(j));
        }
      }
      buckets[b].clear();
    }
  };
  std::vector<int> edges;
  for (const RoadwayLeg& l : legs) edges.push_back(l.edge);
  if (with_neighbours) {
    for (const RoadwayLeg& l : legs) {
      const RoadwayEdge& e = graph_.edges[static_cast<std::size_t>(l.edge)];
      for (const int end : {e.from, e.to}) {
        for (const int k : graph_.nodes[static_cast<std::size_t>(end)].edges) edges.push_back(k);
      }
    }
  }
  for (const int k : edges) {
    const RoadwayEdge& e = graph_.edges[static_cast<std::size_t>(k)];
    for (const Cell c : e.cells) seed(c, clearance_.at(c) + margin_m);
    for (const int end : {e.from, e.to}) {
      const Cell c = graph_.nodes[static_cast<std::size_t>(end)].cell;
      seed(c, clearance_.at(c) + margin_m);
    }
    spread();
  }
  for (const Cell c : {start, goal}) {
    if (grid_.contains(c)) seed(c, clearance_.at(c) + margin_m);
  }
  spread();
  return count * kBlock * kBlock;
}

CorridorRoute CorridorSearch::search(AStar& astar, Cell start, Cell goal, const SearchParams& params,
                                     const CorridorParams& corridor, const CancelToken* cancel, SearchObserver* observer) const {
  corridor.validate();
  CorridorRoute r;
  auto full = [&] {
    r.search = astar.search(start, goal, params, observer, cancel, landmarks_);
    r.full_search = true;
    r.roadways.clear();
    return r;
  };
  if (!grid_.contains(start) || !grid_.contains(goal)) return full();  // the full search names the problem
  const Attachment a = attach(start, corridor.attach_m), b = attach(goal, corridor.attach_m);
  if (!a.found || !b.found) return full();
  const double lambda = params.width_term == WidthTerm::InCost ? params.lambda : 0.0;
  std::vector<std::uint8_t> avoid(graph_.edges.size(), 0);
  double best = 0, second = 0;
  r.roadways = corridor_edges(a, b, lambda, avoid, &best);
  if (r.roadways.empty()) return full();
  // The next cheapest way round the inner roadways of the cheapest, when it is close.
  for (std::size_t k = 1; k + 1 < r.roadways.size(); ++k) avoid[static_cast<std::size_t>(r.roadways[k].edge)] = 1;
  std::vector<RoadwayLeg> both = r.roadways, other;
  if (r.roadways.size() > 2) {
    other = corridor_edges(a, b, lambda, avoid, &second);
    if (!other.empty() && second <= kAlternative * best) both.insert(both.end(), other.begin(), other.end());
    else other.clear();
  }
  SearchParams refine = params;
  refine.heuristic_weight = std::max(params.heuristic_weight, corridor.refine_weight);
  for (r.widenings = 0; r.widenings <= corridor.max_widenings; ++r.widenings) {
    r.corridor_cells = corridor_cells(both, start, goal, corridor.margin_m * std::pow(2.0, r.widenings), r.widenings > 0);
    r.search = astar.search_within(region(), start, goal, refine, observer, cancel, landmarks_);
    if (r.search.status != SearchStatus::NoPath) {
      if (r.search.status != SearchStatus::Found) r.roadways.clear();
      // Which of the two ways the route took: the one whose corridor holds all of it, or
      // else more of it (a route may cross from one to the other where they meet).
      if (r.search.status == SearchStatus::Found && !other.empty()) {
        // The spread's budgets of a way's corridor mark its cells until the next spread.
        const double margin = corridor.margin_m * std::pow(2.0, r.widenings);
        auto held = [&](const std::vector<RoadwayLeg>& way) {
          corridor_cells(way, start, goal, margin, r.widenings > 0);
          const SearchRegion in = region();
          return std::count_if(r.search.path.begin(), r.search.path.end(), [&](Cell c) { return in.contains(c); });
        };
        const auto by_first = held(r.roadways);
        if (by_first < static_cast<std::ptrdiff_t>(r.search.path.size()) && held(other) > by_first) r.roadways = other;
      }
      return r;
    }
  }
  r.widenings = corridor.max_widenings;
  return full();
}

}  // namespace drift
