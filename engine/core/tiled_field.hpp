#pragma once
// TiledField: one value for every cell of a width x height grid, kept in square tiles of
// kSide x kSide cells. A tile none of whose cells was ever given a value other than the
// field's fill (rock, unknown ground) is not stored and reads as the fill, so a field's
// memory grows with the roadway's area, not with the map's extent: on a 2 km x 1 km level
// at 0.1 m, 28 % of the 32-cell tiles hold free space. Copies share their tiles and a tile
// is copied at its first write (a replan's map copies its base's fields, then changes a few
// tiles); a field is written by one thread, and read by any once written.
#include <algorithm>
#include <cstddef>
#include <cstdint>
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
      : width_(width), height_(height), tiles_x_((width + kSide - 1) >> kShift), fill_(fill),
        tiles_(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>((height + kSide - 1) >> kShift)) {}

  int width() const { return width_; }
  int height() const { return height_; }
  T fill() const { return fill_; }
  bool matches(int width, int height) const { return width_ == width && height_ == height; }

  T at(Cell c) const {
    const T* t = tiles_[tile_of(c)].get();
    return t ? t[cell_in_tile(c)] : fill_;
  }
  void set(Cell c, T v) {
    std::shared_ptr<T[]>& t = tiles_[tile_of(c)];
    if (!t) {
      if (v == fill_) return;
      t = std::make_shared<T[]>(kTileCells, fill_);
    } else if (t.use_count() > 1) {
      auto own = std::make_shared_for_overwrite<T[]>(kTileCells);
      std::copy(t.get(), t.get() + kTileCells, own.get());
      t = std::move(own);
    }
    t[cell_in_tile(c)] = v;
  }

  // Calls f(cell, value) for each cell of the grid in a stored tile, tile by tile: every
  // cell whose value may differ from the fill.
  template <class F>
  void for_each_stored_cell(F&& f) const {
    for (std::size_t i = 0; i < tiles_.size(); ++i) {
      const T* t = tiles_[i].get();
      if (!t) continue;
      const int x0 = static_cast<int>(i % static_cast<std::size_t>(tiles_x_)) << kShift;
      const int y0 = static_cast<int>(i / static_cast<std::size_t>(tiles_x_)) << kShift;
      for (int y = y0; y < y0 + kSide && y < height_; ++y) {
        for (int x = x0; x < x0 + kSide && x < width_; ++x) f(Cell{x, y}, t[cell_in_tile({x, y})]);
      }
    }
  }

  std::size_t stored_tiles() const {
    std::size_t n = 0;
    for (const auto& t : tiles_) n += t != nullptr;
    return n;
  }

  // Row-major: the field as a dense array, to compare fields cell for cell.
  std::vector<T> dense() const {
    std::vector<T> out(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), fill_);
    for_each_stored_cell([&](Cell c, T v) { out[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x)] = v; });
    return out;
  }

 private:
  std::size_t tile_of(Cell c) const {
    return static_cast<std::size_t>(c.y >> kShift) * static_cast<std::size_t>(tiles_x_) + static_cast<std::size_t>(c.x >> kShift);
  }
  static std::size_t cell_in_tile(Cell c) {
    return static_cast<std::size_t>(((c.y & (kSide - 1)) << kShift) | (c.x & (kSide - 1)));
  }

  int width_ = 0, height_ = 0, tiles_x_ = 0;
  T fill_{};
  std::vector<std::shared_ptr<T[]>> tiles_;  // row-major by tile; null: every cell the fill
};

}  // namespace drift
