#pragma once
// Reads a grid map by its file extension: .yaml / .yml (ROS map_server) or .map (Moving AI).
#include <string>

#include "engine/grid/occupancy_grid.hpp"

namespace drift {

enum class MapFileKind { Ros, MovingAi };

// Throws EngineError(InvalidArgument) for an unknown extension, else what the reader throws.
MapFileKind map_file_kind(const std::string& path);
OccupancyGrid read_map_file(const std::string& path, std::int64_t max_cells = kDefaultMaxCells);

}  // namespace drift
