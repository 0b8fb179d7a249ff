#include "engine/cloud/import_params.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "engine/cloud/up_axis.hpp"
#include "engine/core/engine_error.hpp"

namespace drift {

std::string format_metres(double v) {
  std::ostringstream o;
  o.precision(v < 1 ? 2 : 3);
  o << v;
  return o.str();
}

void ImportParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, "import: " + what);
  };
  require(std::isfinite(resolution) && resolution >= 0.01 && resolution <= 10.0, "resolution must be in [0.01, 10] m");
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(crop_min[i]) && std::isfinite(crop_max[i]) && crop_min[i] < crop_max[i],
            "the crop box must be finite with min < max");
  }
  require(std::isfinite(voxel) && voxel >= 0.0 && voxel <= 1.0, "voxel must be in [0, 1] m");
  require(outlier_neighbours >= 0 && outlier_neighbours <= 26, "outlier_neighbours must be in 0..26");
  require(std::isfinite(stray_gap) && stray_gap >= 1.0 && stray_gap <= 1000.0, "stray_gap must be in [1, 1000] m");
  require(std::isfinite(stray_share) && stray_share >= 0.0 && stray_share < 0.5, "stray_share must be in [0, 0.5)");
  parse_up_axis(up);
  require(std::isfinite(ground_cell) && ground_cell >= 0.1 && ground_cell <= 5.0, "ground_cell must be in [0.1, 5] m");
  require(std::isfinite(max_slope) && max_slope >= 1.0 && max_slope <= 45.0, "max_slope must be in [1, 45] deg");
  require(std::isfinite(max_step) && max_step >= 0.0 && max_step <= 2.0, "max_step must be in [0, 2] m");
  require(level >= -1 && level <= 1000, "level must be -1 (the one with most floor) or 0..1000");
  require(std::isfinite(floor_threshold) && floor_threshold > 0.0 && floor_threshold <= 1.0, "floor_threshold must be in (0, 1] m");
  require(std::isfinite(max_floor_tilt) && max_floor_tilt > 0.0 && max_floor_tilt <= 45.0, "max_floor_tilt must be in (0, 45] deg");
  require(ransac_iterations >= 10 && ransac_iterations <= 100000, "ransac_iterations must be in 10..100000");
  require(std::isfinite(floor_band) && floor_band > 0.0 && floor_band <= 2.0, "floor_band must be in (0, 2] m");
  require(std::isfinite(wall_min) && std::isfinite(wall_max) && wall_min >= floor_band && wall_min < wall_max && wall_max <= 20.0,
          "the wall band must satisfy floor_band <= wall_min < wall_max <= 20 m");
  require(min_wall_points >= 1 && min_wall_points <= 1000, "min_wall_points must be in 1..1000");
  require(close_holes >= 0 && close_holes <= 10, "close_holes must be in 0..10");
  require(std::isfinite(max_speck_m2) && max_speck_m2 >= 0.0 && max_speck_m2 <= 4.0, "max_speck_m2 must be in [0, 4] m^2");
  require(std::isfinite(max_passer_m2) && max_passer_m2 >= 0.0 && max_passer_m2 <= 20.0, "max_passer_m2 must be in [0, 20] m^2");
  require(raster_window >= 64 && raster_window <= 65536, "raster_window must be in 64..65536 cells");
  require(max_cells >= 1 && read.max_whole_points >= 1 && read.max_streamed_points >= 1 && read.chunk_points >= 1,
          "limits must be positive");
}

}  // namespace drift
