#include "engine/grid/map_file.hpp"

#include <filesystem>

#include "engine/core/engine_error.hpp"
#include "engine/grid/movingai_io.hpp"
#include "engine/grid/ros_map_io.hpp"

namespace drift {

MapFileKind map_file_kind(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml") return MapFileKind::Ros;
  if (ext == ".map") return MapFileKind::MovingAi;
  throw EngineError(ErrorCode::InvalidArgument,
                    "'" + path + "': a map file must end in .yaml, .yml (ROS) or .map (Moving AI)");
}

OccupancyGrid read_map_file(const std::string& path, std::int64_t max_cells) {
  switch (map_file_kind(path)) {
    case MapFileKind::Ros: return read_ros_map(path, max_cells);
    case MapFileKind::MovingAi: return read_movingai_map(path, max_cells);
  }
  return {};
}

}  // namespace drift
