#include "engine/global/planning_map.hpp"

#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/grid/inflation.hpp"

namespace drift {

void PlanningMapParams::validate() const {
  if (!std::isfinite(robot_radius) || robot_radius < 0.0 || robot_radius > 100.0) {
    throw EngineError(ErrorCode::InvalidArgument, "robot_radius must be in [0, 100] m");
  }
  penalty.validate();
}

PlanningMap::PlanningMap(OccupancyGrid grid, const PlanningMapParams& params)
    : grid_(std::move(grid)), params_(params) {
  params_.validate();
  clearance_ = DistanceField(grid_);
  width_ = RoadwayWidth(grid_);
  traversable_ = inflate(grid_, clearance_, params_.robot_radius);
  penalty_ = width_penalty(width_, params_.penalty);
}

}  // namespace drift
