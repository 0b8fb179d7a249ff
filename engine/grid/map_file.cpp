#include "engine/grid/map_file.hpp"

#include <filesystem>

#include "engine/core/engine_error.hpp"
#include "engine/grid/movingai_io.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/grid/tile_directory.hpp"

namespace drift {

MapFileKind map_file_kind(const std::string& path) {
  std::string name = path;
  while (name.size() > 1 && name.back() == '/') name.pop_back();  // a directory, written "level.tiles/"
  const std::string ext = std::filesystem::path(name).extension().string();
  if (ext == ".yaml" || ext == ".yml") return MapFileKind::Ros;
  if (ext == ".map") return MapFileKind::MovingAi;
  if (ext == ".tiles") return MapFileKind::Tiles;
  throw EngineError(ErrorCode::InvalidArgument, "'" + path +
                                                    "': a map must end in .yaml, .yml (ROS), .map (Moving AI) or "
                                                    ".tiles (a tile directory)");
}

OccupancyGrid read_map_file(const std::string& path, std::int64_t max_cells) {
  switch (map_file_kind(path)) {
    case MapFileKind::Ros: return read_ros_map(path, max_cells);
    case MapFileKind::MovingAi: return read_movingai_map(path, max_cells);
    case MapFileKind::Tiles: return read_tile_directory(path, max_cells);
  }
  return {};
}

void write_map_file(const OccupancyGrid& grid, const std::string& path, const std::string& image_ext) {
  switch (map_file_kind(path)) {
    case MapFileKind::Ros: return write_ros_map(grid, path, image_ext);
    case MapFileKind::Tiles: write_tile_directory(grid, path); return;
    case MapFileKind::MovingAi: break;
  }
  throw EngineError(ErrorCode::InvalidArgument, "'" + path + "': Moving AI maps are read, never written");
}

}  // namespace drift
