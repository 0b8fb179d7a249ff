#pragma once
// import_cloud: a roadway point cloud (PCD or PLY) to a closed roadway grid map, paper 2.1.
//
// Stages: load with PCL's readers (any fields; x, y, z are used) -> drop non-finite points ->
// crop -> VoxelGrid downsample -> outlier removal (isolated voxels, see the .cpp for why not
// PCL's StatisticalOutlierRemoval) -> fit the floor (RANSAC plane within max_floor_tilt of
// horizontal, on a 200 k-point sample; of the two largest such planes, floor and roof, the
// lower one) and level the cloud so the floor is z = 0 -> keep the floor band
// and the wall band -> rasterise: a cell is free where floor was seen and no wall point
// fell, occupied where wall points fell, unknown elsewhere -> clean up with OpenCV (close
// small holes in free space, drop tiny occupied specks) -> unknown closed as occupied, so no
// route leaves the scanned roadway. The grid's origin is the levelled cloud's minimum
// corner less one cell.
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
