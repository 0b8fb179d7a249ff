#include "engine/cloud/cloud_import.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/cloud/cloud_load.hpp"
#include "engine/cloud/cloud_raster.hpp"
#include "engine/cloud/ground_map.hpp"
#include "engine/cloud/height_bands.hpp"
#include "engine/cloud/level_plane.hpp"
#include "engine/cloud/up_axis.hpp"
#include "engine/cloud/voxel_thinning.hpp"
#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

class Stages {
 public:
  Stages(ImportReport& report, ImportObserver* observer, const CancelToken* cancel)
      : report_(report), observer_(observer), cancel_(cancel), t0_(std::chrono::steady_clock::now()), last_(t0_) {}
  // Ends a stage; false when the import was cancelled.
  bool done(const std::string& name, std::int64_t points, double fraction) {
    const auto now = std::chrono::steady_clock::now();
    report_.stages.push_back({name, points, std::chrono::duration<double, std::milli>(now - last_).count()});
    report_.total_ms = std::chrono::duration<double, std::milli>(now - t0_).count();
    last_ = now;
    return progress(name, fraction);
  }
  // Within a long stage too; false when the import was cancelled.
  bool progress(const std::string& name, double fraction) {
    if (observer_) observer_->on_progress(name, fraction);
    return !(cancel_ && cancel_->cancelled());
  }

 private:
  ImportReport& report_;
  ImportObserver* observer_;
  const CancelToken* cancel_;
  std::chrono::steady_clock::time_point t0_, last_;
};

// A cloud that stands taller than twice its narrowest span, under 10 m across, is on its
// side: a roadway is not. The extents are the dense box's, read along the turned axes.
void refuse_on_its_side(const Box3& dense, const UpAxis& up) {
  const int a = up.axis, b = (a + 1) % 3, c = (a + 2) % 3;
  const double tall = dense.hi[a] - dense.lo[a], across = std::min(dense.hi[b] - dense.lo[b], dense.hi[c] - dense.lo[c]);
  if (across < 10.0 && tall > 2.0 * across) {
    throw EngineError(ErrorCode::InvalidArgument, "with " + up.name() + " up" + (up.found ? " (found)" : "") + " the cloud stands " +
                                                      format_metres(tall) + " m tall and only " + format_metres(across) +
                                                      " m across: not a roadway's floor; if its up axis is another, give it (--up x|y|z|-x|-y|-z)");
  }
}

}  // namespace

ImportResult import_cloud(const std::string& path, const ImportParams& params, ImportObserver* observer,
                          const CancelToken* cancel) {
  params.validate();
  ImportResult result;
  ImportReport& report = result.report;
  Stages stages(report, observer, cancel);
  auto cancelled = [&] {
    result.status = ImportStatus::Cancelled;
    return result;
  };

  // Load: a file of fixed records is read a chunk at a time, twice, by the thinning; any
  // other is read whole by PCL and stays in its buffer until the voxels have thinned it.
  CloudReader cloud(path, params.read);
  report.fields = cloud.fields();
  report.streamed = cloud.streamed();
  const std::int64_t total = cloud.count();
  if (total == 0) throw EngineError(ErrorCode::InvalidArgument, "the cloud holds no points");
  if (!stages.done("load", total, 0.05)) return cancelled();

  // Downsample: hashed voxels, never finer than the grid.
  const double leaf = params.voxel > 0.0 ? std::min(params.voxel, params.resolution) : params.resolution;
  if (params.voxel > params.resolution) {
    report.warnings.push_back("the voxel (" + format_metres(params.voxel) + " m) was coarser than the resolution; " + format_metres(leaf) + " m was used");
  }
  report.voxel_m = leaf;
  Box3 crop;
  for (int k = 0; k < 3; ++k) crop.lo[k] = params.crop_min[k], crop.hi[k] = params.crop_max[k];
  ThinningCounts counts;
  ThinningLimits limits;
  limits.max_voxels = params.read.max_whole_points;
  limits.progress = [&](double f) { return stages.progress("downsample", 0.05 + 0.4 * f); };
  VoxelCloud voxels = thin_to_voxels(cloud, leaf, crop, &counts, limits);
  cloud.release();
  if (counts.stopped) return cancelled();
  report.non_finite_points = counts.non_finite;
  report.out_of_range_points = counts.out_of_range;
  report.outside_crop_points = counts.outside_crop;
  if (counts.non_finite == total) throw EngineError(ErrorCode::InvalidArgument, "the cloud holds no finite points (all NaN or infinite)");
  if (counts.kept == 0) throw EngineError(ErrorCode::InvalidArgument, "no points inside the crop box");
  if (voxels.points.size() == 1) {
    throw EngineError(ErrorCode::InvalidArgument, "every point of the cloud lies in one " + format_metres(leaf) + " m voxel: it is not a scan");
  }
  if (counts.out_of_range > 0) report.warnings.push_back(std::to_string(counts.out_of_range) + " points far outside the scan were dropped");
  if (!stages.done("downsample", static_cast<std::int64_t>(voxels.points.size()), 0.45)) return cancelled();

  report.isolated_points = drop_isolated_voxels(voxels, params.outlier_neighbours);
  if (report.isolated_points < 0) {
    report.isolated_points = 0;
    report.warnings.push_back("most points have no neighbour within a " + format_metres(leaf) + " m voxel: the cloud is sparser than the voxels, and no outliers were removed");
  }
  if (!stages.done("outliers", static_cast<std::int64_t>(voxels.points.size()), 0.5)) return cancelled();

  Box3 dense;
  report.stray_points = drop_strays(voxels, 2.0, params.stray_gap, params.stray_share, &dense);
  for (int k = 0; k < 3; ++k) report.dense_box[k] = dense.lo[k], report.dense_box[3 + k] = dense.hi[k];
  if (report.stray_points > 0) {
    report.warnings.push_back(std::to_string(report.stray_points) + " stray points more than " + format_metres(params.stray_gap) +
                              " m from the dense scan were dropped");
  }
  std::vector<ScanPoint> points = std::move(voxels.points);
  const std::vector<std::uint32_t> weights = std::move(voxels.counts);
  voxels = {};
  if (points.size() < 100) {
    throw EngineError(ErrorCode::InvalidArgument, "too few distinct points left (" + std::to_string(points.size()) +
                                                      " voxels of " + format_metres(leaf) + " m): not a scan of a roadway");
  }
  int narrow = 0;
  for (int k = 0; k < 3; ++k) narrow += dense.hi[k] - dense.lo[k] < 1.0;
  if (narrow >= 2) throw EngineError(ErrorCode::InvalidArgument, "the cloud spans less than a metre on two axes: not a scan of a roadway");
  if (!stages.done("strays", static_cast<std::int64_t>(points.size()), 0.55)) return cancelled();

  // Up: given or found, then turned to +z.
  UpAxis up = parse_up_axis(params.up);
  if (up.found) up = detect_up_axis(points, weights);
  report.up_axis = up.name();
  report.up_detected = up.found;
  turn_up(points, up);
  refuse_on_its_side(dense, up);
  if (!stages.done("up", static_cast<std::int64_t>(points.size()), 0.6)) return cancelled();

  // Level: a tilted scanner's floor plane onto z = 0.
  if (params.level_floor && !fit_level_plane(points, params, report.floor_plane)) {
    report.warnings.push_back("no one floor plane holds a tenth of the scan (grades or ramps): its frame was taken as level");
  } else if (params.level_floor) {
    report.floor_tilt_deg = plane_tilt_deg(report.floor_plane);
    level_points(points, report.floor_plane);
  }
  if (!stages.done("floor", static_cast<std::int64_t>(points.size()), 0.7)) return cancelled();

  // The local ground: grades, ramps and levels.
  GroundParams gp;
  gp.cell = params.ground_cell;
  gp.max_slope_deg = params.max_slope;
  gp.max_step = params.max_step;
  gp.level = params.level;
  const GroundMap ground = find_ground(points, gp);
  for (const GroundLevel& l : ground.levels) report.levels.push_back({l.floor_m2, l.z_min, l.z_max});
  report.level = ground.chosen;
  report.grade_p50_deg = ground.grade_p50_deg;
  report.grade_p95_deg = ground.grade_p95_deg;
  report.grade_max_deg = ground.grade_max_deg;
  report.steep_patches = ground.steep_patches;
  report.ground = preview_of(ground);
  if (ground.levels.size() > 1) {
    report.warnings.push_back(std::to_string(ground.levels.size()) + " levels found where floors pass over one another; level " +
                              std::to_string(ground.chosen) + " was imported (--level N for another)");
  }

  HeightBands bands = split_by_height(points, ground, params);
  points = {};
  report.floor_coverage = bands.coverage;
  report.floor_points = static_cast<std::int64_t>(bands.floor.size());
  report.wall_points = static_cast<std::int64_t>(bands.walls.size());
  report.levelled_tilt_deg = fitted_tilt_deg(bands.level_floor);
  if (report.floor_coverage < 0.25 || bands.floor.size() < 100) {
    throw EngineError(ErrorCode::InvalidArgument,
                      "no floor found covering a plausible part of the cloud: " + std::to_string(static_cast<int>(100 * report.floor_coverage)) +
                          " % of its footprint with " + report.up_axis + " up" + (up.found ? " (found)" : "") +
                          "; if the cloud's up axis is another, give it (--up x|y|z|-x|-y|-z)");
  }
  if (bands.walls.size() * 200 < bands.floor.size()) {
    throw EngineError(ErrorCode::InvalidArgument, "the cloud is one plane with nothing standing on it (no walls found): not a scan of a roadway");
  }
  if (!stages.done("ground", report.floor_points + report.wall_points, 0.85)) return cancelled();

  std::optional<OccupancyGrid> grid =
      rasterise(bands, ground, params, leaf, report, [&](double f) { return stages.progress("raster", 0.85 + 0.15 * f); });
  if (!grid) return cancelled();
  result.grid = std::move(*grid);
  stages.done("raster", report.free_cells, 1.0);
  return result;
}

}  // namespace drift
