#pragma once
// import_cloud: a roadway point cloud (PCD or PLY) to a closed roadway grid map, paper 2.1
// with a local ground. The stages, each in its own file:
//   load (cloud_load, headers checked first by cloud_file_checks) -> hashed voxels, isolated
//   voxels, stray parts (voxel_thinning) -> the up axis, given or found (up_axis) -> a tilted
//   scanner's floor plane levelled (level_plane) -> the local ground: grades, ramps, levels
//   (ground_map) -> each point by its height above the floor beneath it (height_bands) -> the
//   grid: density against resolution, walls, clean-up, unknown closed (cloud_raster).
// The grid's origin is the imported points' minimum corner less one cell.
#include <string>

#include "engine/cloud/import_params.hpp"
#include "engine/core/cancel_token.hpp"
#include "engine/grid/occupancy_grid.hpp"

namespace drift {

class ImportObserver {
 public:
  virtual ~ImportObserver() = default;
  // fraction of the whole import done [0, 1], with the stage now running.
  virtual void on_progress(const std::string& stage, double fraction) = 0;
};

enum class ImportStatus { Done, Cancelled };

struct ImportResult {
  ImportStatus status = ImportStatus::Done;
  OccupancyGrid grid;
  ImportReport report;
};

// Throws EngineError: NotFound for a missing file, InvalidFormat for a file PCL cannot read
// or one without x, y, z, InvalidArgument for an empty or all-NaN cloud, a cloud with no
// floor, or bad parameters, TooLarge past the point or cell limits.
ImportResult import_cloud(const std::string& path, const ImportParams& params, ImportObserver* observer = nullptr,
                          const CancelToken* cancel = nullptr);

}  // namespace drift
