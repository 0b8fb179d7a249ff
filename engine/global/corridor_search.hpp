#pragma once
// Hierarchical routing: a search on the roadway graph picks the corridor (the roadways from
// the start's to the goal's, cheapest by centre-line length plus the width term along it),
// with the next cheapest way that avoids its inner roadways when that costs at most
// kAlternative times as much (the A* cuts bends, so near ties on the centre lines are not
// ties on the route); the improved A* refines the route inside that corridor (its
// roadways' free space plus a margin). If the refinement fails the corridor widens (a
// larger margin and the roadways next to it); only if that fails too does the full search
// run. The route also names the roadways it uses.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "engine/core/cancel_token.hpp"
#include "engine/global/astar.hpp"
#include "engine/global/landmark_heuristic.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/roadway_graph.hpp"

namespace drift {

struct CorridorParams {
  double margin_m = 1.0;        // free space kept beyond a roadway's walls' reach [m]
  int max_widenings = 2;        // each doubles the margin and adds the next roadways
  double attach_m = 30.0;       // how far from a roadway's centre line a start or goal may be [m]
  // The refinement's heuristic weight (SearchParams::heuristic_weight; the full search keeps
  // the request's): at most 0.2 % over the corridor's best cost. On the 2 km level at 0.1 m
  // the landmarks fall 1.7 m short all along a 3.5 km route, and the search expanded the
  // roadway's whole width: 502 k cells, against 99 k at this weight for the same cost.
  double refine_weight = 1.002;
  void validate() const;        // throws EngineError(InvalidArgument)
};

// A roadway segment the route uses and how much of it [m] (part of the first and last).
struct RoadwayLeg {
  int edge = 0;
  double length_m = 0;
};

struct CorridorRoute {
  SearchResult search;
  std::vector<RoadwayLeg> roadways;  // start to goal; empty after the full search
  int widenings = 0;
  bool full_search = false;          // the corridor failed; the route is the full search's
  std::size_t corridor_cells = 0;    // of the last corridor tried (of its 4 x 4 blocks)
};

// Which edge or node each skeleton cell of a graph is: built once per graph.
class RoadwayIndex {
 public:
  RoadwayIndex(const RoadwayGraph& graph, const OccupancyGrid& grid);
  struct Owner {
    int edge = -1;  // -1: a node's cell
    int node = -1;
    int position = 0;  // along the edge's cells
  };
  const Owner* find(std::int64_t cell) const;

 private:
  std::unordered_map<std::int64_t, Owner> owners_;
};

class CorridorSearch {
 public:
  // free_space: the map as loaded (the corridor is its free cells); astar: over the cells the
  // robot's centre may take (PlanningMap::traversable), reused between searches.
  // penalty: the width penalty of every cell (PlanningMap::penalty), for the graph's costs
  // to carry the width term as the search's do; null for none.
  // landmarks: bounds on the searches' costs, built on the AStar's grid (PlanningMap::
  // traversable), taken by the refinement and the full search where they hold; null for
  // none. It must outlive the search.
  CorridorSearch(const OccupancyGrid& free_space, const DistanceField& clearance, const RoadwayGraph& graph,
                 const TiledField<std::uint16_t>* penalty = nullptr, const LandmarkHeuristic* landmarks = nullptr);
  // It keeps references: no temporaries.
  CorridorSearch(const OccupancyGrid&&, const DistanceField&, const RoadwayGraph&, const TiledField<std::uint16_t>* = nullptr,
                 const LandmarkHeuristic* = nullptr) = delete;
  CorridorSearch(const OccupancyGrid&, const DistanceField&&, const RoadwayGraph&, const TiledField<std::uint16_t>* = nullptr,
                 const LandmarkHeuristic* = nullptr) = delete;
  CorridorSearch(const OccupancyGrid&, const DistanceField&, const RoadwayGraph&&, const TiledField<std::uint16_t>* = nullptr,
                 const LandmarkHeuristic* = nullptr) = delete;
  static constexpr double kAlternative = 1.25;
  CorridorRoute search(AStar& astar, Cell start, Cell goal, const SearchParams& params, const CorridorParams& corridor = {},
                       const CancelToken* cancel = nullptr, SearchObserver* observer = nullptr) const;

 private:
  struct Attachment {
    int edge = -1, node = -1;
    double to_from_m = 0, to_to_m = 0;  // along the edge to its `from` and `to` nodes
    bool found = false;
  };
  Attachment attach(Cell c, double reach_m) const;
  // Edges of the cheapest way on the graph between the attachments, start to goal, with how
  // much of each is used (empty when there is none), and its cost; `avoid` marks edges not
  // to take.
  std::vector<RoadwayLeg> corridor_edges(const Attachment& a, const Attachment& b, double lambda,
                                         const std::vector<std::uint8_t>& avoid, double* cost) const;
  // Marks the corridor's blocks in this thread's spread budgets, which hold them as a search
  // region (region()) until its next spread; returns the cells of those blocks.
  std::size_t corridor_cells(const std::vector<RoadwayLeg>& legs, Cell start, Cell goal, double margin_m,
                             bool with_neighbours) const;
  SearchRegion region() const;
  static constexpr int kBlockShift = 2, kBlock = 1 << kBlockShift;  // the corridor's blocks: 4 x 4 cells

  const OccupancyGrid& grid_;
  const DistanceField& clearance_;
  const RoadwayGraph& graph_;
  RoadwayIndex index_;
  std::vector<double> penalty_along_;  // each edge's width penalty integrated along it [m]
  const LandmarkHeuristic* landmarks_;
  int blocks_x_, blocks_y_;
  std::vector<std::uint8_t> block_free_;  // a block holds a free cell
};

// Hierarchical routing on one planning map: its landmarks (built here, a few seconds on a
// whole level) and the corridor search over its graph with them. It refers to the map and
// the graph, which must outlive it; it is neither copied nor moved (the search refers to
// the landmarks beside it).
struct CorridorRouting {
  CorridorRouting(const PlanningMap& map, const RoadwayGraph& graph, const LandmarkParams& landmark_params = {})
      : landmarks(map.traversable(), &map.penalty(), landmark_params),
        search(map.grid(), map.clearance(), graph, &map.penalty(), &landmarks) {}
  CorridorRouting(const CorridorRouting&) = delete;
  CorridorRouting& operator=(const CorridorRouting&) = delete;
  LandmarkHeuristic landmarks;
  CorridorSearch search;
};

}  // namespace drift
