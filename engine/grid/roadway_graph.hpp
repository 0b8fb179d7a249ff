#pragma once
// RoadwayGraph: a map's roadways as a mine speaks of them: junctions and dead ends (nodes),
// and the roadway segments between them (edges), each with its centre line, length, width
// profile and clearance. Extracted from the skeleton of the free space
// (free_space_skeleton.hpp): skeleton branches that only run from the centre line into a
// bump of the wall are pruned, skeleton pixels where three or more branches meet are
// junctions, ends are dead ends, and the several skeleton junctions of one wide crossing
// are merged into one.
#include <cstdint>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

struct RoadwayGraphParams {
  // A branch ending in free space is a spur of the wall, not a drift, when it is no longer
  // than the fall in clearance along it plus this share of the clearance where it leaves.
  double spur_share = 0.5;
  // Pieces of free space whose skeleton is shorter than this are left out (specks) [m].
  double min_piece_m = 1.0;
  double profile_step_m = 1.0;  // spacing of an edge's width profile [m]
  void validate() const;        // throws EngineError(InvalidArgument)
};

enum class RoadwayNodeKind : std::uint8_t { Junction, DeadEnd };
const char* to_string(RoadwayNodeKind k);

struct RoadwayNode {
  RoadwayNodeKind kind = RoadwayNodeKind::Junction;
  Cell cell;                // on the skeleton
  Point2 at;                // its centre [m]
  double clearance_m = 0;   // to the nearest wall
  std::vector<int> edges;   // the edges that meet here (a loop's id twice)
};

struct RoadwayEdge {
  int from = 0, to = 0;         // node ids
  std::vector<Cell> cells;      // its skeleton cells, from .. to, the nodes' cells excluded
  std::vector<Point2> line;     // centre line from node `from` to node `to` [m], simplified
  double length_m = 0;          // along `line`
  double min_width_m = 0;       // wall to wall on the centre line: twice the clearance
  double mean_width_m = 0;
  double min_clearance_m = 0;
  std::vector<float> width_profile_m;  // every profile_step_m from `from`
};

struct RoadwayGraph {
  std::vector<RoadwayNode> nodes;
  std::vector<RoadwayEdge> edges;
  std::size_t count(RoadwayNodeKind k) const;
};

// clearance: the grid's DistanceField. Throws EngineError(InvalidArgument) if its size is not
// the grid's or the parameters are bad.
RoadwayGraph extract_roadway_graph(const OccupancyGrid& grid, const DistanceField& clearance,
                                   const RoadwayGraphParams& params = {});

}  // namespace drift
