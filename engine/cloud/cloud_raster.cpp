#include "engine/cloud/cloud_raster.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "engine/cloud/raster_cleanup.hpp"
#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

// Smallest core a window keeps [cells].
constexpr int kMinBlock = 16;

// The grid's cells over the points, cut into blocks: each block is one window's core.
struct RasterFrame {
  int w = 0, h = 0;
  Point2 origin;
  double res = 0.1;
  int block = 0;  // cells a side
  int blocks_x = 0, blocks_y = 0;

  // The cell a point falls in; false outside the grid.
  bool cell_of(const ScanPoint& q, int& x, int& y) const {
    const double fx = (q.x - origin.x) / res, fy = (q.y - origin.y) / res;
    if (!(fx > -1.0 && fy > -1.0 && fx < w && fy < h)) return false;
    x = static_cast<int>(fx), y = static_cast<int>(fy);  // toward zero, as the cells always were
    return true;
  }
  // The block of the cell a point falls in, or of the nearest cell when outside.
  std::size_t block_of(const ScanPoint& q) const {
    const int x = static_cast<int>(std::clamp((q.x - origin.x) / res, 0.0, w - 1.0));
    const int y = static_cast<int>(std::clamp((q.y - origin.y) / res, 0.0, h - 1.0));
    return static_cast<std::size_t>(x / block) + static_cast<std::size_t>(y / block) * static_cast<std::size_t>(blocks_x);
  }
};

// A band's points ordered by block, with where each block's points start (and the end).
struct BlockedBand {
  const std::vector<ScanPoint>* points = nullptr;
  std::vector<std::size_t> start;
};

// Orders the points by block in place: a counting sort that swaps each point into the next
// free place of its block, so no second copy of a band is held.
BlockedBand order_by_block(std::vector<ScanPoint>& points, const RasterFrame& f) {
  const std::size_t n = static_cast<std::size_t>(f.blocks_x) * static_cast<std::size_t>(f.blocks_y);
  BlockedBand band{&points, std::vector<std::size_t>(n + 1, 0)};
  std::vector<std::size_t>& start = band.start;
  if (n == 1) {
    start[1] = points.size();
    return band;
  }
  for (const ScanPoint& q : points) ++start[f.block_of(q) + 1];
  for (std::size_t b = 0; b < n; ++b) start[b + 1] += start[b];
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t b = 0; b < n; ++b) {
    while (next[b] < start[b + 1]) {
      const std::size_t k = f.block_of(points[next[b]]);
      if (k == b) ++next[b];
      else std::swap(points[next[b]], points[next[k]++]);
    }
  }
  return band;
}

// The blocks a window's cells lie in.
struct BlockSpan {
  int x0, x1, y0, y1;  // inclusive
};
BlockSpan blocks_under(const cv::Rect& area, const RasterFrame& f) {
  return {area.x / f.block, (area.x + area.width - 1) / f.block, area.y / f.block, (area.y + area.height - 1) / f.block};
}

// Calls put(x, y) for each point of the band whose cell lies in the window, at its place there.
template <class Put>
void for_each_in(const BlockedBand& band, const RasterFrame& f, const cv::Rect& area, Put&& put) {
  const BlockSpan s = blocks_under(area, f);
  for (int by = s.y0; by <= s.y1; ++by) {
    for (int bx = s.x0; bx <= s.x1; ++bx) {
      const std::size_t b = static_cast<std::size_t>(bx) + static_cast<std::size_t>(by) * static_cast<std::size_t>(f.blocks_x);
      for (std::size_t i = band.start[b]; i < band.start[b + 1]; ++i) {
        int x = 0, y = 0;
        if (f.cell_of((*band.points)[i], x, y) && area.contains({x, y})) put(x - area.x, y - area.y);
      }
    }
  }
}

std::size_t points_under(const BlockedBand& band, const RasterFrame& f, const cv::Rect& area) {
  const BlockSpan s = blocks_under(area, f);
  std::size_t n = 0;
  for (int by = s.y0; by <= s.y1; ++by) {
    const std::size_t row = static_cast<std::size_t>(by) * static_cast<std::size_t>(f.blocks_x);
    n += band.start[row + static_cast<std::size_t>(s.x1) + 1] - band.start[row + static_cast<std::size_t>(s.x0)];
  }
  return n;
}

struct Bands {
  BlockedBand floor, walls, head, above;
};

// What the rules leave in one window, and the cells they cleared in its core.
struct WindowMasks {
  cv::Mat wall, free;  // 8-bit, 255 = set
  std::int64_t passer_cells = 0, speck_cells = 0;
};

// Rasterises the window `area` (grid cells) from the points in it and runs the rules over
// it; `core` is in the window's own cells. Exact wherever the rules' reach from the cell
// stays inside the window or meets only the grid's own edge.
WindowMasks raster_window(const Bands& bands, const GroundMap& ground, const ImportParams& params, const RasterFrame& f,
                          const ImportReport& report, const cv::Rect& area, const cv::Rect& core) {
  const int w = area.width, h = area.height;
  const double res = f.res;
  // The wall band's points a cell, counted to 65535 (far past any wall threshold: the counts
  // are only compared with it); whether the floor, a person's head height or something higher
  // has a point there, a byte a cell.
  cv::Mat wall_hits(h, w, CV_16U, cv::Scalar(0));
  cv::Mat floor_seen(h, w, CV_8U, cv::Scalar(0)), head_seen(h, w, CV_8U, cv::Scalar(0)), above_seen(h, w, CV_8U, cv::Scalar(0));
  auto mark = [](cv::Mat& m) { return [&m](int x, int y) { m.at<std::uint8_t>(y, x) = 255; }; };
  for_each_in(bands.floor, f, area, mark(floor_seen));
  for_each_in(bands.walls, f, area, [&](int x, int y) {
    std::uint16_t& n = wall_hits.at<std::uint16_t>(y, x);
    n += n < 65535;
  });
  for_each_in(bands.head, f, area, mark(head_seen));
  for_each_in(bands.above, f, area, mark(above_seen));
  const int r = report.evidence_radius_cells;
  if (r > 0) {
    const int k = 2 * r + 1;
    // Sums saturate at 65535, as the counts do.
    cv::boxFilter(wall_hits, wall_hits, CV_16U, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
    const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, {k, k});
    cv::dilate(floor_seen, floor_seen, square);
    cv::dilate(head_seen, head_seen, square);
    cv::dilate(above_seen, above_seen, square);
  }
  WindowMasks m{cv::Mat(h, w, CV_8U, cv::Scalar(0)), cv::Mat(h, w, CV_8U, cv::Scalar(0))};
  cv::Mat &wall_mask = m.wall, &free_mask = m.free;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall_hits.at<std::uint16_t>(y, x) >= report.wall_threshold) wall_mask.at<std::uint8_t>(y, x) = 255;
      else if (floor_seen.at<std::uint8_t>(y, x)) free_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  wall_hits.release();
  // The ground patch under a window cell's centre.
  auto patch_at = [&](int x, int y) { return ground.patch_of(f.origin.x + (area.x + x + 0.5) * res, f.origin.y + (area.y + y + 0.5) * res); };
  // Holes in the floor's points (a sparse scan pattern) inside the ground, away from its
  // edges, are floor: the ground was found there.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall_mask.at<std::uint8_t>(y, x) || free_mask.at<std::uint8_t>(y, x)) continue;
      const std::int64_t at = patch_at(x, y);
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
  const CleanupGeometry geometry{res, r};
  if (params.max_speck_m2 > 0.0) fill_unseen_pockets(wall_mask, free_mask, params.max_speck_m2, geometry);
  // What reaches over a person's height, for both rules below (one dilation of the window).
  const cv::Mat over = params.max_passer_m2 > 0.0 || params.max_speck_m2 > 0.0 ? reaching_over(above_seen) : cv::Mat();
  // The walls the core holds, before and after a rule: what it cleared there.
  auto core_walls = [&] { return static_cast<std::int64_t>(cv::countNonZero(wall_mask(core))); };
  if (params.max_passer_m2 > 0.0) {
    // Steep ground is an obstacle of its own (its floor's returns are walls): kept, as what
    // reaches over a person is, so a person beside it is measured alone. Widened as the
    // walls are.
    cv::Mat kept(h, w, CV_8U, cv::Scalar(0));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::int64_t at = patch_at(x, y);
        if (at >= 0 && ground.kind[static_cast<std::size_t>(at)] == PatchKind::Steep) kept.at<std::uint8_t>(y, x) = 255;
      }
    }
    if (r > 0) {
      const int k = 2 * r + 1;
      cv::dilate(kept, kept, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
    }
    kept |= over;
    const std::int64_t before = core_walls();
    clear_passers_by(wall_mask, free_mask, floor_seen, head_seen, kept, params.max_passer_m2, geometry);
    m.passer_cells = before - core_walls();
  }
  if (params.max_speck_m2 > 0.0) {
    const std::int64_t before = core_walls();
    drop_specks(wall_mask, free_mask, over, params.max_speck_m2, geometry);
    m.speck_cells = before - core_walls();
  }
  if (params.close_holes > 0) {
    const int k = 2 * params.close_holes + 1;
    cv::morphologyEx(free_mask, free_mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
    free_mask.setTo(0, wall_mask);  // never over a wall
  }
  return m;
}

}  // namespace

std::optional<OccupancyGrid> rasterise(HeightBands& bands, const GroundMap& ground, const ImportParams& params, double leaf,
                                       ImportReport& report, const std::function<bool(double)>& keep_going) {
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

  // The grid: the points' extent with a cell of margin.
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
  RasterFrame f;
  f.w = static_cast<int>(wx), f.h = static_cast<int>(wy);
  f.origin = {x0 - res, y0 - res};
  f.res = res;
  // The wall threshold follows the density: a wall through a cell (and the cells round it
  // that count for it) leaves about `expected` points in the wall band; a fifth of that
  // is a wall, less is the scatter of returns in the air of a real scan (dust, the person
  // carrying the scanner), which was seen to dot a real drift with false obstacles.
  const double spacing = std::max(report.point_spacing_m, leaf);
  const int evidence_side = 2 * report.evidence_radius_cells + 1;  // the cells whose points count for a cell, a side
  const double expected = evidence_side * (res / spacing) * ((params.wall_max - params.wall_min) / spacing);
  // At most 65535, where the counts stop: that many points in a cell are a wall whatever the density.
  report.wall_threshold = std::max(params.min_wall_points, static_cast<int>(std::min(65535.0, std::round(0.2 * expected))));

  // The layers are held a window at a time, never over the whole grid: each window is a
  // core and, round it, as far as the rules reach (the evidence's widening, the clean-up,
  // the closing), so its core comes out as a whole-grid raster would make it. A window
  // with no point in it stays as the grid's fill.
  const int r = report.evidence_radius_cells;
  const int halo = r + cleanup_reach(params.max_speck_m2, params.max_passer_m2, {res, r}) + 2 * params.close_holes + 1;
  // A core at least two thirds of the margin, so the windows never work more than 16 times
  // the grid's cells, however far the rules reach (fine cells, large limits): the window
  // then grows past raster_window, and at most to the whole grid.
  f.block = std::max({kMinBlock, params.raster_window - 2 * halo, (2 * halo + 2) / 3});
  f.blocks_x = (f.w + f.block - 1) / f.block, f.blocks_y = (f.h + f.block - 1) / f.block;
  Bands blocked{order_by_block(bands.floor, f), order_by_block(bands.walls, f), order_by_block(bands.head, f), order_by_block(bands.above, f)};
  OccupancyGrid grid(f.w, f.h, res, f.origin, params.keep_unknown ? CellState::Unknown : CellState::Occupied, params.max_cells);
  const cv::Rect whole(0, 0, f.w, f.h);
  for (int by = 0; by < f.blocks_y; ++by) {
    for (int bx = 0; bx < f.blocks_x; ++bx) {
      const cv::Rect core = cv::Rect(bx * f.block, by * f.block, f.block, f.block) & whole;
      const cv::Rect area = cv::Rect(core.x - halo, core.y - halo, core.width + 2 * halo, core.height + 2 * halo) & whole;
      const std::size_t points = points_under(blocked.floor, f, area) + points_under(blocked.walls, f, area) +
                                 points_under(blocked.head, f, area) + points_under(blocked.above, f, area);
      if (points > 0) {
        const WindowMasks m = raster_window(blocked, ground, params, f, report, area, core - area.tl());
        ++report.raster_windows;
        report.passer_cells += m.passer_cells;
        report.speck_cells += m.speck_cells;
        // The grid's own edge keeps the fill: a cell of margin.
        for (int y = std::max(core.y, 1); y < std::min(core.y + core.height, f.h - 1); ++y) {
          for (int x = std::max(core.x, 1); x < std::min(core.x + core.width, f.w - 1); ++x) {
            if (m.wall.at<std::uint8_t>(y - area.y, x - area.x)) grid.set({x, y}, CellState::Occupied);
            else if (m.free.at<std::uint8_t>(y - area.y, x - area.x)) grid.set({x, y}, CellState::Free);
          }
        }
      }
      const double done = static_cast<double>(by * f.blocks_x + bx + 1) / (static_cast<double>(f.blocks_x) * f.blocks_y);
      if (keep_going && !keep_going(done)) return std::nullopt;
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
