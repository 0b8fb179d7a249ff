#pragma once
// PlanningMap: a loaded grid with everything a search needs precomputed once: the
// clearance, the roadway width, the grid inflated by the robot radius and the width
// penalty. Immutable after construction, so one map can serve many searches at once.
#include <span>
#include <vector>

#include "engine/global/width_penalty.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/grid/roadway_width.hpp"

namespace drift {

struct PlanningMapParams {
  // A tracked mine handling robot about 1.0 m x 0.6 m: its circumscribed radius [m].
  double robot_radius = 0.6;
  WidthPenaltyParams penalty;
  void validate() const;  // throws EngineError(InvalidArgument)
};

class PlanningMap {
 public:
  PlanningMap(OccupancyGrid grid, const PlanningMapParams& params);

  const OccupancyGrid& grid() const { return grid_; }               // as loaded
  const OccupancyGrid& traversable() const { return traversable_; } // inflated
  const DistanceField& clearance() const { return clearance_; }
  const RoadwayWidth& roadway_width() const { return width_; }
  std::span<const float> penalty() const { return penalty_; }
  const PlanningMapParams& params() const { return params_; }

 private:
  OccupancyGrid grid_;
  PlanningMapParams params_;
  DistanceField clearance_;
  RoadwayWidth width_;
  OccupancyGrid traversable_;
  std::vector<float> penalty_;
};

}  // namespace drift
