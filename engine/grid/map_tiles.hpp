#pragma once
// MapTiles: a grid's image as a level-of-detail pyramid of square tiles, for a view that
// fetches only what it shows. The finest level (levels() - 1) is a pixel a cell; each level
// below halves the previous, so level 0 fits the whole map in one tile. A pixel of a coarser
// level is free when any of its cells is, else occupied when any is, else unknown: a
// roadway never vanishes when zoomed out. Pixels take map_saver's values (254 free,
// 0 occupied, 205 unknown) and rows run from the top, as the map image's do; tile (x, y)
// counts from the top-left, as web map tiles do. A tile of one value (all rock, all
// unknown) is kept as that value, so memory grows with the roadways, not the extent; any
// other is kept as the PNG it is served as (a 2 km level's finest tiles were 191 MB of
// pixels at 0.1 m).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"

namespace drift {

class MapTiles {
 public:
  static constexpr int kTileSize = 256;  // [pixels]

  // The number of levels a width x height map has: 1 + ceil(log2(max side / kTileSize)).
  static int level_count(int width, int height);

  explicit MapTiles(const OccupancyGrid& grid);

  int levels() const { return static_cast<int>(levels_.size()); }
  // Tiles across and down at level z (0 <= z < levels()).
  int columns(int z) const;
  int rows(int z) const;
  bool has_tile(int z, int x, int y) const;
  // The tile as a PNG (8-bit grey), kTileSize square but narrower at the right and lower
  // edges. Throws EngineError(NotFound) for a tile outside the pyramid.
  std::string tile_png(int z, int x, int y) const;
  // A 64-bit FNV-1a hash of the map's size and cells: the same for the same image, so a
  // view's cached tiles stay valid exactly as long as it is.
  std::uint64_t fingerprint() const { return fingerprint_; }
  // The bytes held for the tiles' PNGs (tiles of one value cost none).
  std::size_t stored_bytes() const;

 private:
  struct Tile {
    std::uint8_t value = 0;  // the tile's value when png is empty
    std::string png;         // the tile's image, when it is not of one value
  };
  struct Level {
    int width = 0, height = 0;  // [pixels]
    int columns = 0, rows = 0;  // [tiles]
    std::vector<Tile> tiles;    // row-major by tile
  };
  // Cuts a dense image (row 0 at the top) into tiles.
  static Level cut(const std::vector<std::uint8_t>& image, int width, int height);

  std::vector<Level> levels_;  // levels_[0] is the coarsest
  std::uint64_t fingerprint_ = 0;
};

}  // namespace drift
