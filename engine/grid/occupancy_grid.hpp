#pragma once
// OccupancyGrid: a 2D grid of free / occupied / unknown cells with a resolution [m/cell]
// and the world position of its lower-left corner. Cell (0, 0) is the lower-left cell;
// this class holds the one world <-> cell conversion of the engine. The cells are kept in
// tiles (TiledField): a tile all rock or all unknown ground takes no memory.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/core/tiled_field.hpp"

namespace drift {

enum class CellState : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

// The largest grid the engine accepts by default [cells]; callers may pass their own limit.
inline constexpr std::int64_t kDefaultMaxCells = 64LL * 1024 * 1024;

// The one cell limit: whether width x height cells are at most max_cells. Each side is
// checked first, as a file's header may claim sizes whose product overflows (found by
// fuzzing).
inline bool within_cell_limit(std::int64_t width, std::int64_t height, std::int64_t max_cells) {
  return width <= max_cells && height <= max_cells && width * height <= max_cells;
}
// Throws EngineError(TooLarge) "<what> of W x H cells exceeds the limit of N cells" past it.
void require_within_cell_limit(std::int64_t width, std::int64_t height, std::int64_t max_cells, const std::string& what);

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // Throws EngineError for a non-positive size, a resolution that is not finite and > 0,
  // a non-finite origin, or more than max_cells cells.
  OccupancyGrid(int width, int height, double resolution, Point2 origin = {},
                CellState fill = CellState::Free, std::int64_t max_cells = kDefaultMaxCells);

  int width() const { return width_; }
  int height() const { return height_; }
  std::int64_t cell_count() const { return static_cast<std::int64_t>(width_) * height_; }
  double resolution() const { return resolution_; }  // [m/cell]
  Point2 origin() const { return origin_; }            // lower-left corner of cell (0,0) [m]
  double origin_yaw() const { return origin_yaw_; }    // [rad], kept for ROS round trips
  void set_origin_yaw(double yaw) { origin_yaw_ = yaw; }

  bool contains(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  std::int64_t index(Cell c) const { return static_cast<std::int64_t>(c.y) * width_ + c.x; }
  Cell cell_of_index(std::int64_t i) const {
    return {static_cast<int>(i % width_), static_cast<int>(i / width_)};
  }

  CellState at(Cell c) const { return cells_.at(c); }
  void set(Cell c, CellState s) { cells_.set(c, s); }
  // Tiles written cell by cell that came out all one state stop taking memory: for readers
  // that set every cell.
  void compact() { cells_.compact(); }
  bool is_free(Cell c) const { return contains(c) && at(c) == CellState::Free; }

  // World -> cell, the one conversion: the cell whose square holds p; none off the grid
  // (or for a NaN).
  std::optional<Cell> cell_at(Point2 p) const;
  bool contains_point(Point2 p) const { return cell_at(p).has_value(); }
  bool is_free_at(Point2 p) const;  // p on a free cell
  // The same conversion for points that may lie off the grid (saturated far away, never
  // overflowing): for searches and windows that reach past the edge.
  Cell cell_towards(Point2 p) const;
  // The cells whose squares meet the box from lo to hi, clipped to the grid (x0 > x1 or
  // y0 > y1 when it misses the grid).
  struct CellBox {
    int x0, y0, x1, y1;
  };
  CellBox cells_within(Point2 lo, Point2 hi) const;
  // Every cell of the box (clipped to the grid) set to s; whole tiles of it then take no memory.
  void fill(const CellBox& box, CellState s);
  // Calls found(x, y) for each cell of the box (within the grid) that is not free, row by
  // row, until it returns true; whether one did. Free tiles and runs of eight free cells are
  // passed over whole: most of a box around the robot is free roadway.
  template <class F>
  bool find_not_free(const CellBox& box, F&& found) const;
  // Cell -> world: the centre of a cell.
  Point2 centre_of(Cell c) const;

  // The cells in their tiles: for scans along rows (TiledField::run_at, copy_row).
  const TiledField<CellState>& cells() const { return cells_; }
  // Row y's cells from x0 on, n of them, into out.
  void copy_row(int y, int x0, int n, CellState* out) const { cells_.copy_row(y, x0, n, out); }

  std::int64_t count(CellState s) const;
  // The cells in each state, in one pass.
  struct StateCounts {
    std::int64_t free = 0, occupied = 0, unknown = 0;
    void add(std::span<const CellState> cells);  // counts these cells too
    bool operator==(const StateCounts&) const = default;
  };
  StateCounts counts() const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Point2 origin_{};
  double origin_yaw_ = 0.0;
  TiledField<CellState> cells_;
};

template <class F>
bool OccupancyGrid::find_not_free(const CellBox& box, F&& found) const {
  static_assert(static_cast<int>(CellState::Free) == 0, "a run of free cells is a run of zero bytes");
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1;) {
      const TiledField<CellState>::Run run = cells_.run_at({x, y});
      const int end = std::min(box.x1 + 1, x + run.n);
      if (!run.cells) {
        if (run.value != CellState::Free) {
          for (; x < end; ++x) {
            if (found(x, y)) return true;
          }
        }
        x = end;
        continue;
      }
      // Eight cells at a time, each looked at only when one of them is not free.
      const CellState* cell = run.cells;
      for (; x + 8 <= end; x += 8, cell += 8) {
        std::uint64_t eight;
        std::memcpy(&eight, cell, sizeof eight);
        if (eight == 0) continue;
        for (int k = 0; k < 8; ++k) {
          if (cell[k] != CellState::Free && found(x + k, y)) return true;
        }
      }
      for (; x < end; ++cell, ++x) {
        if (*cell != CellState::Free && found(x, y)) return true;
      }
    }
  }
  return false;
}

// True when nothing but free cells lies on the segment from a to b (sampled every half a
// cell): a line of sight on the grid, for the robot seeing a mover or a scanner a wall.
bool line_of_sight(const OccupancyGrid& grid, Point2 a, Point2 b);

}  // namespace drift
