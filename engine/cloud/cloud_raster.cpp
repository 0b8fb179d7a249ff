#include "engine/cloud/cloud_raster.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "engine/cloud/raster_cleanup.hpp"
#include "engine/core/engine_error.hpp"

namespace drift {

OccupancyGrid rasterise(const HeightBands& bands, const GroundMap& ground, const ImportParams& params, double leaf, ImportReport& report) {
  // How far apart the floor's points lie, against the grid's cells.
  const double ground_area = static_cast<double>(ground.ground_patches) * ground.cell * ground.cell;
  report.point_spacing_m = std::sqrt(ground_area / static_cast<double>(bands.floor.size()));
  const double res = params.resolution;
  const double ratio = report.point_spacing_m / res;
  if (ratio > 4.0) {
    const double works = std::ceil(report.point_spacing_m / 4.0 * 100.0) / 100.0;
    throw EngineError(ErrorCode::InvalidArgument, "the floor's points lie " + format_metres(report.point_spacing_m) + " m apart, far coarser than a " +
                                                      format_metres(res) + " m grid (its walls would have gaps); use a resolution of " +
                                                      format_metres(works) + " m or coarser");
  }
  // A sparse cloud: each cell takes the points of the cells round it, so walls stay whole.
  report.evidence_radius_cells = ratio > 1.25 ? static_cast<int>(std::ceil(ratio - 0.25)) - 1 : 0;
  if (report.evidence_radius_cells > 0) {
    report.warnings.push_back("the points lie " + format_metres(report.point_spacing_m) + " m apart, more than the " + format_metres(res) +
                              " m cells: each cell takes the points within " + std::to_string(report.evidence_radius_cells) +
                              " cells (walls a little thicker)");
  }

  // Rasterise.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto* set : {&bands.floor, &bands.walls}) {
    for (const auto& q : *set) {
      x0 = std::min(x0, double{q.x}), y0 = std::min(y0, double{q.y}), x1 = std::max(x1, double{q.x}), y1 = std::max(y1, double{q.y});
    }
  }
  const double wx = std::floor((x1 - x0) / res) + 3, wy = std::floor((y1 - y0) / res) + 3;  // one cell of margin
  if (wx * wy > static_cast<double>(params.max_cells)) {
    throw EngineError(ErrorCode::TooLarge, "a " + format_metres(res) + " m grid of this cloud would have " +
                                               std::to_string(static_cast<long long>(wx * wy)) + " cells, over the limit of " +
                                               std::to_string(params.max_cells));
  }
  const int w = static_cast<int>(wx), h = static_cast<int>(wy);
  const Point2 origin{x0 - res, y0 - res};
  // The wall band's points a cell, counted to 65535 (far past any wall threshold: the counts
  // are only compared with it); whether the floor, a person's head height or something higher
  // has a point there, a byte a cell. That keeps a kilometre's grid small.
  cv::Mat wall_hits(h, w, CV_16U, cv::Scalar(0));
  cv::Mat floor_seen(h, w, CV_8U, cv::Scalar(0)), head_seen(h, w, CV_8U, cv::Scalar(0)), above_seen(h, w, CV_8U, cv::Scalar(0));
  auto cell_of = [&](const ScanPoint& q) {
    return std::pair{static_cast<int>((q.x - origin.x) / res), static_cast<int>((q.y - origin.y) / res)};
  };
  auto inside = [&](std::pair<int, int> c) { return c.first >= 0 && c.second >= 0 && c.first < w && c.second < h; };
  auto bin = [&](const ScanPoint& q, cv::Mat& m) {
    if (const auto c = cell_of(q); inside(c)) {
      std::uint16_t& n = m.at<std::uint16_t>(c.second, c.first);
      n += n < 65535;
    }
  };
  auto mark = [&](const ScanPoint& q, cv::Mat& m) {
    if (const auto c = cell_of(q); inside(c)) m.at<std::uint8_t>(c.second, c.first) = 255;
  };
  for (const ScanPoint& q : bands.floor) mark(q, floor_seen);
  for (const ScanPoint& q : bands.walls) bin(q, wall_hits);
  for (const ScanPoint& q : bands.head) mark(q, head_seen);
  for (const ScanPoint& q : bands.above) mark(q, above_seen);
  if (report.evidence_radius_cells > 0) {
    const int k = 2 * report.evidence_radius_cells + 1;
    // Sums saturate at 65535, as the counts do.
    cv::boxFilter(wall_hits, wall_hits, CV_16U, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
    const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, {k, k});
    cv::dilate(floor_seen, floor_seen, square);
    cv::dilate(head_seen, head_seen, square);
    cv::dilate(above_seen, above_seen, square);
  }
  // The wall threshold follows the density: a wall through a cell (and the cells round it
  // that count for it) leaves about `expected` points in the wall band; a fifth of that
  // is a wall, less is the scatter of returns in the air of a real scan (dust, the person
  // carrying the scanner), which was seen to dot a real drift with false obstacles.
  const double spacing = std::max(report.point_spacing_m, leaf);
  const int window = 2 * report.evidence_radius_cells + 1;
  const double expected = window * (res / spacing) * ((params.wall_max - params.wall_min) / spacing);
  // At most 65535, where the counts stop: that many points in a cell are a wall whatever the density.
  report.wall_threshold = std::max(params.min_wall_points, static_cast<int>(std::min(65535.0, std::round(0.2 * expected))));
  cv::Mat free_mask(h, w, CV_8U, cv::Scalar(0)), wall_mask(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall_hits.at<std::uint16_t>(y, x) >= report.wall_threshold) wall_mask.at<std::uint8_t>(y, x) = 255;
      else if (floor_seen.at<std::uint8_t>(y, x)) free_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  // Holes in the floor's points (a sparse scan pattern) inside the ground, away from its
  // edges, are floor: the ground was found there.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall_mask.at<std::uint8_t>(y, x) || free_mask.at<std::uint8_t>(y, x)) continue;
      const std::int64_t at = ground.patch_of(origin.x + (x + 0.5) * res, origin.y + (y + 0.5) * res);
      if (at < 0) continue;
      const auto px = static_cast<int>(at % ground.width), py = static_cast<int>(at / ground.width);
      bool interior = px >= 1 && py >= 1 && px + 1 < ground.width && py + 1 < ground.height;
      for (int dy = -1; dy <= 1 && interior; ++dy) {
        for (int dx = -1; dx <= 1 && interior; ++dx) interior = ground.kind[static_cast<std::size_t>(py + dy) * ground.width + px + dx] == PatchKind::Ground;
      }
      if (interior) free_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  // Clean-up (engine/cloud/raster_cleanup): unseen pockets inside free space are floor; the
  // people seen as the scanner went by, and small islands standing alone in free space, go.
  // On the real handheld scans both were thin vertical returns 0.3-1.7 m up, strung along
  // the drift at each step of the person carrying the scanner, which otherwise closed the
  // drift to the robot. What hides its floor, reaches higher or is larger is kept.
  const CleanupGeometry geometry{res, report.evidence_radius_cells};
  if (params.max_speck_m2 > 0.0) fill_unseen_pockets(wall_mask, free_mask, params.max_speck_m2, geometry);
  // What reaches over a person's height, for both rules below (one dilation of the grid).
  const cv::Mat over = params.max_passer_m2 > 0.0 || params.max_speck_m2 > 0.0 ? reaching_over(above_seen) : cv::Mat();
  if (params.max_passer_m2 > 0.0) {
    // Steep ground is an obstacle of its own (its floor's returns are walls): kept, as what
    // reaches over a person is, so a person beside it is measured alone. Widened as the
    // walls are.
    cv::Mat kept(h, w, CV_8U, cv::Scalar(0));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::int64_t at = ground.patch_of(origin.x + (x + 0.5) * res, origin.y + (y + 0.5) * res);
        if (at >= 0 && ground.kind[static_cast<std::size_t>(at)] == PatchKind::Steep) kept.at<std::uint8_t>(y, x) = 255;
      }
    }
    if (report.evidence_radius_cells > 0) {
      const int k = 2 * report.evidence_radius_cells + 1;
      cv::dilate(kept, kept, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
    }
    kept |= over;
    report.passer_cells = clear_passers_by(wall_mask, free_mask, floor_seen, head_seen, kept, params.max_passer_m2, geometry);
  }
  if (params.max_speck_m2 > 0.0) report.speck_cells = drop_specks(wall_mask, free_mask, over, params.max_speck_m2, geometry);
  if (params.close_holes > 0) {
    const int k = 2 * params.close_holes + 1;
    cv::morphologyEx(free_mask, free_mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
    free_mask.setTo(0, wall_mask);  // never over a wall
  }
  OccupancyGrid grid(w, h, res, origin, params.keep_unknown ? CellState::Unknown : CellState::Occupied, params.max_cells);
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      if (wall_mask.at<std::uint8_t>(y, x)) grid.set({x, y}, CellState::Occupied);
      else if (free_mask.at<std::uint8_t>(y, x)) grid.set({x, y}, CellState::Free);
    }
  }
  grid.compact();
  const OccupancyGrid::StateCounts n = grid.counts();
  report.free_cells = n.free;
  report.occupied_cells = n.occupied;
  report.unknown_cells = n.unknown;
  return grid;
}

}  // namespace drift
