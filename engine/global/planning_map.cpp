#include "engine/global/planning_map.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

// The one rule of the traversable grid: free where some grid heading fits the footprint.
CellState traversable_state(std::uint8_t mask) { return mask != 0 ? CellState::Free : CellState::Occupied; }

}  // namespace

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
    : grid_(std::move(grid)), params_((params.validate(), params)), checker_(grid_, clearance_, params_.footprint) {
  build_fields();
}

PlanningMap::PlanningMap(const PlanningMap& base, OccupancyGrid grid)
    : grid_(std::move(grid)),
      params_(base.params_),
      clearance_(base.clearance_),
      width_(base.width_),
      headings_(base.headings_),
      traversable_(base.traversable_),
      penalty_(base.penalty_),
      checker_(grid_, clearance_, params_.footprint) {
  const OccupancyGrid& was = base.grid_;
  bool only_blocked = grid_.width() == was.width() && grid_.height() == was.height() &&
                      grid_.resolution() == was.resolution() && grid_.origin().x == was.origin().x &&
                      grid_.origin().y == was.origin().y;
  std::vector<Cell> blocked;
  if (only_blocked) {
    grid_.cells().for_each_difference(was.cells(), [&](Cell c) {
      only_blocked = only_blocked && was.at(c) == CellState::Free;
      blocked.push_back(c);
    });
  }
  if (!only_blocked) {
    build_fields();
    return;
  }
  if (blocked.empty()) return;
  // The clearance falls only near the new cells, and no farther from them than the largest
  // clearance on the map: beyond that every cell is nearer an old obstacle.
  OccupancyGrid::CellBox box = clearance_.add_blocked_cells(blocked, base.clearance_.largest() + grid_.resolution());
  // The masks and the turning room are computed again where the clearance may have fallen
  // and within a mask's reach of a blocked cell.
  const int reach = heading_mask_reach(params_.footprint, params_.margin, grid_.resolution());
  for (const Cell c : blocked) {
    box = {std::min(box.x0, c.x - reach), std::min(box.y0, c.y - reach), std::max(box.x1, c.x + reach),
           std::max(box.y1, c.y + reach)};
  }
  box = {std::max(box.x0, 0), std::max(box.y0, 0), std::min(box.x1, grid_.width() - 1),
         std::min(box.y1, grid_.height() - 1)};
  update_heading_masks(headings_, grid_, clearance_, params_.footprint, params_.margin, box);
  update_traversable(box);
  // The penalty where W and o changed (along the chords through the blocked cells) and in
  // the box.
  std::vector<Cell> cells = width_.block(grid_, blocked);
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) cells.push_back({x, y});
  }
  update_penalty(penalty_, width_, clearance_, params_.footprint, params_.margin, params_.penalty, cells);
}

void PlanningMap::build_fields() {
  clearance_ = DistanceField(grid_);
  width_ = RoadwayWidth(grid_);
  headings_ = heading_masks(grid_, clearance_, params_.footprint, params_.margin);
  // Tile by tile: a masks' tile not stored is one state, only a stored one is read a cell at
  // a time; the tiles that come out all one state are then not stored.
  traversable_ = grid_;
  headings_.for_each_unstored_tile([&](int x0, int y0, int x1, int y1, std::uint8_t mask) { traversable_.fill({x0, y0, x1, y1}, traversable_state(mask)); });
  headings_.for_each_stored_cell([&](Cell c, std::uint8_t mask) { traversable_.set(c, traversable_state(mask)); });
  traversable_.compact();
  penalty_ = width_penalty(width_, params_.penalty);
  add_turning_room_penalty(penalty_, clearance_, params_.footprint, params_.margin, params_.penalty);
}

void PlanningMap::update_traversable(OccupancyGrid::CellBox box) {
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) traversable_.set({x, y}, traversable_state(headings_.at({x, y})));
  }
}

}  // namespace drift
