#pragma once
// The outside reference for our A*: Boost Graph Library's astar_search on the same grid,
// built as an explicit graph whose edges are the moves A* may make (the corner rule is
// expressed by leaving the forbidden diagonal edges out) and whose weights are the same
// step costs.
#include <cstdint>
#include <memory>

#include "engine/core/geometry.hpp"
#include "engine/core/tiled_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift::test {

class BglGridAStar {
 public:
  // penalty may be null (classic costs); otherwise steps cost width_step_cost(..., lambda).
  // headings (heading_masks.hpp) may be null; otherwise a step into a cell needs the bit of
  // its direction.
  BglGridAStar(const OccupancyGrid& grid, bool corner_rule, const TiledField<std::uint16_t>* penalty = nullptr,
               double lambda = 0.0, const TiledField<std::uint8_t>* headings = nullptr);
  ~BglGridAStar();
  // The optimal path cost from start to goal [m], or infinity when there is none.
  double search(Cell start, Cell goal);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace drift::test
