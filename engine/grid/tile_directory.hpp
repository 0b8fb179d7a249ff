#pragma once
// A map as a directory of tiles with an index (docs/map_formats.md): for maps too large for
// one image, read and written a tile at a time, so neither ever holds the whole image. Tiles
// that are all one state (all rock, all unknown, all free) have no file: the index says
// their state. A stored tile is a map_saver PNG (ros_map_io.hpp: 254 free, 0 occupied, 205
// unknown, row 0 at the top), with its CRC-32 in the index.
//
//   <name>.tiles/index.txt      the index
//   <name>.tiles/<tx>_<ty>.png  tile tx (from the left), ty (from the bottom)
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"
#include "engine/grid/ros_map_io.hpp"

namespace drift {

// Maps of more cells are best kept as tile directories (drift serve stores them so).
inline constexpr std::int64_t kDefaultTileMapsOverCells = 16LL << 20;
inline constexpr int kDefaultTileSide = 128;  // [cells]: 12.8 m at 0.1 m, a third of a mine level all rock

struct TileIndex {
  enum class Kind : std::uint8_t { Free, Occupied, Unknown, Image };
  struct Tile {
    Kind kind = Kind::Occupied;
    std::uint32_t crc = 0;  // of the tile's PNG file, for Kind::Image
  };
  int width = 0, height = 0;  // [cells]
  double resolution = 0.0;    // [m/cell]
  double origin[3] = {0, 0, 0};  // [m, m, rad]
  int tile_side = kDefaultTileSide;
  int tiles_x = 0, tiles_y = 0;
  OccupancyGrid::StateCounts counts;  // the whole map's cells in each state
  std::vector<Tile> tiles;            // tiles_x * tiles_y, row-major from the bottom left
};

// The index's path in a tile directory, and a tile file's.
std::string tile_index_path(const std::string& dir);
std::string tile_file_path(const std::string& dir, int tx, int ty);

// Parses an index. Throws EngineError: InvalidFormat naming the line for a bad line, a tile
// out of range or listed twice, a tile missing from the index; TooLarge for a map over
// max_cells (before any tile is read).
TileIndex parse_tile_index(const std::string& text, std::int64_t max_cells = kDefaultMaxCells);
std::string tile_index_text(const TileIndex& index);

// Reads the index (what a map listing needs) and checks that each tile it lists as a file is
// there; throws as parse_tile_index does, and NotFound without an index or a tile's file.
TileIndex read_tile_index(const std::string& dir, std::int64_t max_cells = kDefaultMaxCells);

// Reads the whole map, a tile at a time. Throws EngineError as read_tile_index does, and:
// NotFound for a tile file the index lists that is not there; InvalidFormat for a tile that
// does not match the index (its checksum, its size, a state other than the index's, the
// map's counts).
OccupancyGrid read_tile_directory(const std::string& dir, std::int64_t max_cells = kDefaultMaxCells);

// Writes the grid as a tile directory at dir (which must end in ".tiles"): into a temporary
// directory beside it, renamed into place when complete, so dir is never half written; an
// old map at dir is swapped out in the same step (renameat2's RENAME_EXCHANGE), then
// removed. Throws EngineError(InvalidArgument) for a tile side outside 16-4096, IoError when
// writing fails (the temporary directory is removed). Returns the index it wrote.
TileIndex write_tile_directory(const OccupancyGrid& grid, const std::string& dir, int tile_side = kDefaultTileSide);

// A ROS map's image file (PGM P5 or PNG, read by map_server's rule for info's thresholds)
// written as a tile directory, a row at a time: for an upload too large to hold. Throws
// EngineError as MapImageRows does, TooLarge over max_cells (from the header), and as
// write_tile_directory does; leaves nothing at dir when it throws. Returns the index.
TileIndex ros_image_to_tile_directory(const std::string& image_path, const RosMapInfo& info, const std::string& dir,
                                      std::int64_t max_cells = kDefaultMaxCells, int tile_side = kDefaultTileSide);

}  // namespace drift
