#pragma once
// TiledField: one value for every cell of a width x height grid, kept in square tiles of
// kSide x kSide cells. A tile all of whose cells hold one value (rock, unknown ground, the
// field's fill) is not stored: it keeps that one value. So a field's memory grows with the
// roadway's area, not with the map's extent: on a 2 km x 1 km level at 0.1 m, 28 % of the
// 32-cell tiles hold free space. Copies share their tiles and a tile is copied at its first
// write (a replan's map copies its base's fields, then changes a few tiles); a field is
// written by one thread, and read by any once written.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "engine/core/geometry.hpp"

namespace drift {

template <class T>
class TiledField {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  static constexpr int kShift = 5, kSide = 1 << kShift;
  static constexpr std::size_t kTileCells = std::size_t{1} << (2 * kShift);

  TiledField() = default;
  TiledField(int width, int height, T fill)
      : width_(width), height_(height), tiles_x_((width + kSide - 1) >> kShift),
        tiles_(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>((height + kSide - 1) >> kShift)), one_(tiles_.size(), fill) {}

  int width() const { return width_; }
  int height() const { return height_; }
  bool matches(int width, int height) const { return width_ == width && height_ == height; }

  T at(Cell c) const {
    const std::size_t i = tile_of(c);
    const T* t = tiles_[i].get();
    return t ? t[cell_in_tile(c)] : one_[i];
  }
  void set(Cell c, T v) {
    const std::size_t i = tile_of(c);
    const T* t = tiles_[i].get();
    if ((t ? t[cell_in_tile(c)] : one_[i]) == v) return;  // a tile shared with a copy stays shared
    own(i)[cell_in_tile(c)] = v;
  }
  // Every cell from (x0, y0) to (x1, y1), inclusive, set to v; the tiles the box covers
  // whole are then not stored.
  void fill(int x0, int y0, int x1, int y1, T v) {
    for (int ty = y0 >> kShift; ty <= y1 >> kShift; ++ty) {
      for (int tx = x0 >> kShift; tx <= x1 >> kShift; ++tx) {
        const Cell o{tx << kShift, ty << kShift};
        const std::size_t i = tile_of(o);
        const int cx1 = std::min(o.x + kSide, width_) - 1, cy1 = std::min(o.y + kSide, height_) - 1;
        if (x0 <= o.x && y0 <= o.y && x1 >= cx1 && y1 >= cy1) {
          tiles_[i].reset();
          one_[i] = v;
          continue;
        }
        for (int y = std::max(y0, o.y); y <= std::min(y1, cy1); ++y) {
          for (int x = std::max(x0, o.x); x <= std::min(x1, cx1); ++x) set({x, y}, v);
        }
      }
    }
  }
  // Each stored tile whose cells on the grid now all hold one value stops being stored.
  void compact() {
    for (std::size_t i = 0; i < tiles_.size(); ++i) {
      const T* t = tiles_[i].get();
      if (!t) continue;
      const Cell o = origin_of(i);
      const int nx = std::min(kSide, width_ - o.x), ny = std::min(kSide, height_ - o.y);
      const T v = t[0];
      bool uniform = true;
      for (int y = 0; y < ny && uniform; ++y) {
        const T* row = t + (static_cast<std::size_t>(y) << kShift);
        uniform = std::all_of(row, row + nx, [v](T u) { return u == v; });
      }
      if (!uniform) continue;
      tiles_[i].reset();
      one_[i] = v;
    }
  }

  // The cells from c along its row to the end of c's tile (or of the grid): a run of `n`
  // values at `cells`, or, for a tile not stored, null and every one `value`.
  struct Run {
    const T* cells;
    T value;
    int n;
  };
  Run run_at(Cell c) const {
    const std::size_t i = tile_of(c);
    const int n = std::min((c.x | (kSide - 1)) + 1, width_) - c.x;
    const T* t = tiles_[i].get();
    return {t ? t + cell_in_tile(c) : nullptr, one_[i], n};
  }
  // Row y's cells from x0 on, n of them, into out.
  void copy_row(int y, int x0, int n, T* out) const {
    for (int x = x0; x < x0 + n;) {
      const Run r = run_at({x, y});
      const int k = std::min(r.n, x0 + n - x);
      if (r.cells) std::copy(r.cells, r.cells + k, out);
      else std::fill(out, out + k, r.value);
      out += k;
      x += k;
    }
  }

  // Calls f(cell, value) for each cell of the grid in a stored tile, tile by tile: every
  // cell whose value may differ from its tile's one value (for a field with one fill, from
  // the fill).
  template <class F>
  void for_each_stored_cell(F&& f) const {
    for (std::size_t i = 0; i < tiles_.size(); ++i) {
      const T* t = tiles_[i].get();
      if (!t) continue;
      const Cell o = origin_of(i);
      for (int y = o.y; y < o.y + kSide && y < height_; ++y) {
        for (int x = o.x; x < o.x + kSide && x < width_; ++x) f(Cell{x, y}, t[cell_in_tile({x, y})]);
      }
    }
  }

  // Calls f(x0, y0, x1, y1, value) for each tile not stored: every cell from (x0, y0) to
  // (x1, y1), inclusive, holds value.
  template <class F>
  void for_each_unstored_tile(F&& f) const {
    for (std::size_t i = 0; i < tiles_.size(); ++i) {
      if (tiles_[i]) continue;
      const Cell o = origin_of(i);
      f(o.x, o.y, std::min(o.x + kSide, width_) - 1, std::min(o.y + kSide, height_) - 1, one_[i]);
    }
  }

  // The largest value of any cell (T's lowest for a field of no cells).
  T largest() const {
    T m = std::numeric_limits<T>::lowest();
    for_each_unstored_tile([&m](int, int, int, int, T v) { m = std::max(m, v); });
    for_each_stored_cell([&m](Cell, T v) { m = std::max(m, v); });
    return m;
  }

  std::size_t stored_tiles() const {
    std::size_t n = 0;
    for (const auto& t : tiles_) n += t != nullptr;
    return n;
  }

  // Calls f(cell) for each cell whose value differs from other's, a field of the same size:
  // only tiles the two do not share are read, so a copy's few writes are found fast.
  template <class F>
  void for_each_difference(const TiledField& other, F&& f) const {
    for (std::size_t i = 0; i < tiles_.size(); ++i) {
      const T *a = tiles_[i].get(), *b = other.tiles_[i].get();
      if (a == b && (a || one_[i] == other.one_[i])) continue;
      const Cell o = origin_of(i);
      for (int y = o.y; y < o.y + kSide && y < height_; ++y) {
        for (int x = o.x; x < o.x + kSide && x < width_; ++x) {
          const std::size_t j = cell_in_tile({x, y});
          if ((a ? a[j] : one_[i]) != (b ? b[j] : other.one_[i])) f(Cell{x, y});
        }
      }
    }
  }

  // Row-major: the field as a dense array, to compare fields cell for cell.
  std::vector<T> dense() const {
    std::vector<T> out(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
    for (int y = 0; y < height_; ++y) copy_row(y, 0, width_, out.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width_));
    return out;
  }

 private:
  std::size_t tile_of(Cell c) const {
    return static_cast<std::size_t>(c.y >> kShift) * static_cast<std::size_t>(tiles_x_) + static_cast<std::size_t>(c.x >> kShift);
  }
  Cell origin_of(std::size_t tile) const {  // a tile's lower-left cell
    return {static_cast<int>(tile % static_cast<std::size_t>(tiles_x_)) << kShift,
            static_cast<int>(tile / static_cast<std::size_t>(tiles_x_)) << kShift};
  }
  static std::size_t cell_in_tile(Cell c) {
    return static_cast<std::size_t>(((c.y & (kSide - 1)) << kShift) | (c.x & (kSide - 1)));
  }

  // Tile i, stored and this field's own (copied if shared, made of its one value if not
  // stored), to write to.
  T* own(std::size_t i) {
    std::shared_ptr<T[]>& t = tiles_[i];
    if (!t) {
      t = std::make_shared<T[]>(kTileCells, one_[i]);
    } else if (t.use_count() > 1) {
      auto mine = std::make_shared_for_overwrite<T[]>(kTileCells);
      std::copy(t.get(), t.get() + kTileCells, mine.get());
      t = std::move(mine);
    }
    return t.get();
  }

  int width_ = 0, height_ = 0, tiles_x_ = 0;
  std::vector<std::shared_ptr<T[]>> tiles_;  // row-major by tile; null: not stored
  std::vector<T> one_;                       // a tile not stored: the value of all its cells
};

}  // namespace drift
