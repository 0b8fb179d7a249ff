#include "engine/global/planning_map.hpp"

#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/robot/heading_masks.hpp"

namespace drift {

PlanningMapParams PlanningMapParams::for_robot(const RobotParams& robot) {
  PlanningMapParams p;
  p.footprint = robot.footprint;
  p.margin = robot.margin;
  return p;
}

void PlanningMapParams::validate() const {
  if (!std::isfinite(margin) || margin < 0.0 || margin > 2.0) {
    throw EngineError(ErrorCode::InvalidArgument, "margin must be in [0, 2] m");
  }
  penalty.validate();
}

PlanningMap::PlanningMap(OccupancyGrid grid, const PlanningMapParams& params)
    : grid_(std::move(grid)),
      params_(params),
      clearance_((params_.validate(), grid_)),  // parameters checked before the fields are built
      width_(grid_),
      headings_(heading_masks(grid_, clearance_, params_.footprint, params_.margin)),
      traversable_(grid_),
      checker_(grid_, clearance_, params_.footprint) {
  for (int y = 0; y < grid_.height(); ++y) {
    for (int x = 0; x < grid_.width(); ++x) {
      const auto k = static_cast<std::size_t>(grid_.index({x, y}));
      traversable_.set({x, y}, headings_[k] != 0 ? CellState::Free : CellState::Occupied);
    }
  }
  penalty_ = width_penalty(width_, params_.penalty);
  add_turning_room_penalty(penalty_, clearance_, params_.footprint, params_.margin, params_.penalty);
}

}  // namespace drift
