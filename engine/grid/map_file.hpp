#pragma once
// Reads and writes a grid map by its name: .yaml / .yml (ROS map_server), .map (Moving AI,
// read only) or a directory ending in .tiles (tile_directory.hpp).
#include <string>

#include "engine/grid/occupancy_grid.hpp"

namespace drift {

enum class MapFileKind { Ros, MovingAi, Tiles };

// Throws EngineError(InvalidArgument) for an unknown extension, else what the reader throws.
MapFileKind map_file_kind(const std::string& path);
OccupancyGrid read_map_file(const std::string& path, std::int64_t max_cells = kDefaultMaxCells);

// Writes a ROS map (its image as image_ext, ".pgm" or ".png") or a tile directory, each
// atomically. Throws EngineError(InvalidArgument) for a Moving AI name or an unknown one.
void write_map_file(const OccupancyGrid& grid, const std::string& path, const std::string& image_ext = ".pgm");

}  // namespace drift
