#pragma once
// PlanningMap: a loaded grid with everything a search needs precomputed once for one
// footprint and margin: the clearance, the roadway width, the heading masks (where the
// oriented footprint may stand, by the one clearance rule), the grid of cells it may stand
// on at some heading, and the width penalty. Immutable after construction, so one map can
// serve many searches at once; not copyable, as its checker refers to its own fields.
#include <cstdint>

#include "engine/global/width_penalty.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/grid/roadway_width.hpp"
#include "engine/robot/footprint_checker.hpp"
#include "engine/robot/heading_masks.hpp"
#include "engine/robot/robot_params.hpp"

namespace drift {

struct PlanningMapParams {
  Footprint footprint;  // default: the 1.0 m x 0.6 m chassis
  double margin = 0.05; // clearance kept from every wall [m] (the robot's margin)
  WidthPenaltyParams penalty;
  static PlanningMapParams for_robot(const RobotParams& robot);
  void validate() const;  // throws EngineError(InvalidArgument)
};

class PlanningMap {
 public:
  PlanningMap(OccupancyGrid grid, const PlanningMapParams& params);
  // The base map with more cells blocked (grid: the base's grid with some free cells made
  // occupied, e.g. obstacles burned in for a replan). Equal, field by field, to
  // PlanningMap(grid, base.params()), but only the fields near the blocked cells are
  // computed again: a replan on a large map does not rebuild the whole map. A grid that is
  // not such a change of the base's is built from scratch.
  PlanningMap(const PlanningMap& base, OccupancyGrid grid);
  PlanningMap(const PlanningMap&) = delete;
  PlanningMap& operator=(const PlanningMap&) = delete;

  const OccupancyGrid& grid() const { return grid_; }               // as loaded
  const OccupancyGrid& traversable() const { return traversable_; } // fits at some grid heading
  const DistanceField& clearance() const { return clearance_; }
  const RoadwayWidth& roadway_width() const { return width_; }
  const PenaltySteps& penalty() const { return penalty_; }  // in steps (width_penalty.hpp)
  const HeadingMasks& headings() const { return headings_; }
  const FootprintChecker& checker() const { return checker_; }         // on grid()
  const PlanningMapParams& params() const { return params_; }

 private:
  void build_fields();                                  // every field from grid_, from scratch
  void update_traversable(OccupancyGrid::CellBox box);  // from the heading masks, in a box

  OccupancyGrid grid_;
  PlanningMapParams params_;
  DistanceField clearance_;
  RoadwayWidth width_;
  HeadingMasks headings_;
  OccupancyGrid traversable_;
  PenaltySteps penalty_;
  FootprintChecker checker_;
};

}  // namespace drift
