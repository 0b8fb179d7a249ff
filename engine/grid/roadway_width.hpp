#pragma once
// RoadwayWidth: the width information W(n) of paper 2.3 for every free cell.
//
// Through each free cell n we take the four free chords along the grid lines (horizontal,
// vertical and the two diagonals): maximal runs of free cells through n. The roadway's
// cross-section at n is the shortest of the four; W(n) is its length [m], wall to wall,
// and the roadway centre at n is that chord's midpoint, so the centre offset o(n) [m] is
// the distance from n to that midpoint. In a straight roadway this is the perpendicular
// width (within 8% at any heading) and the distance to the centre line.
// Non-free cells have W = 0 and o = 0. Each cell keeps its chord in 4 bytes (its length in
// cells, the cell's place on it, whether it is a diagonal), from which W and o are read
// exactly as they were computed: two floats a cell were 1.6 GB at 200 M cells. The chords
// are kept in tiles (tiled_field.hpp): tiles without free cells are not stored.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/core/tiled_field.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

class RoadwayWidth {
 public:
  RoadwayWidth() = default;
  explicit RoadwayWidth(const OccupancyGrid& grid);

  // Updates W and o for cells of the grid that became non-free (grid is the grid after the
  // change): only the chords through them change, so only the cells of those chords are
  // recomputed, exactly as the constructor would. Returns the cells whose W or o was
  // recomputed (the blocked ones among them).
  std::vector<Cell> block(const OccupancyGrid& grid, std::span<const Cell> blocked);

  int width() const { return width_; }
  int height() const { return height_; }
  float width_at(Cell c) const;          // W(n) [m]
  float centre_offset_at(Cell c) const;  // o(n) [m]
  const TiledField<std::uint32_t>& chords() const { return chords_; }  // as kept

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.0;
  TiledField<std::uint32_t> chords_;  // roadway_width.cpp: Chord; 0 off the free cells
};

}  // namespace drift
