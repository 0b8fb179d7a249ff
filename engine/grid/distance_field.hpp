#pragma once
// DistanceField: for every cell, the clearance [m], the Euclidean distance from the cell's
// centre to the centre of the nearest non-free cell. Cells beyond the map edge count as
// non-free, so a free cell on the border has a clearance of one cell. Non-free cells are 0.
// Kept in tiles (tiled_field.hpp): tiles without free cells are not stored.
#include <vector>

#include "engine/core/tiled_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

class DistanceField {
 public:
  DistanceField() = default;
  // Computed exactly, in integers (squared_distance.hpp), strip_rows rows at a time, so
  // that no dense array of the whole map is held beside the tiles.
  static constexpr int kStripRows = 512;
  explicit DistanceField(const OccupancyGrid& grid, int strip_rows = kStripRows);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  float at(Cell c) const { return values_.at(c); }
  const TiledField<float>& values() const { return values_; }
  float largest() const;  // the largest clearance on the map [m] (0 for none)

  // Updates the field for cells that became non-free (an obstacle added to the grid):
  // distances only fall, so each cell within reach [m] of them takes the smaller of its old
  // value and its distance to them. Exact for every cell whose clearance is below reach.
  // Returns the cells it looked at (none for no cells): every cell that changed is in it.
  OccupancyGrid::CellBox add_blocked_cells(const std::vector<Cell>& cells, double reach);

  // A conservative clearance [m] for an arbitrary point inside the map: the clearance of the
  // cell holding p, less the farthest p can be from that cell's centre and the farthest an
  // obstacle cell's boundary reaches from its centre (each half a cell diagonal).
  // Points outside the map give 0.
  float point_clearance(const OccupancyGrid& grid, Point2 p) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  TiledField<float> values_;  // [m], 0 off the free cells
};

}  // namespace drift
