#include "engine/grid/roadway_layout.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

// OpenCV draws with sub-pixel precision given this many fractional bits.
constexpr int kShift = 4;
constexpr double kScale = 1 << kShift;

cv::Point to_pixel(Point2 p, double resolution) {
  // Pixel centres sit at integer coordinates, so the cell [i, i+1) maps to i.
  return {static_cast<int>(std::lround((p.x / resolution - 0.5) * kScale)),
          static_cast<int>(std::lround((p.y / resolution - 0.5) * kScale))};
}

}  // namespace

OccupancyGrid rasterize_layout(const RoadwayLayout& layout, double resolution, std::int64_t max_cells) {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    throw EngineError(ErrorCode::InvalidArgument, "resolution must be > 0 [m/cell]");
  }
  const double wx = std::ceil(layout.extent_x_m / resolution);
  const double wy = std::ceil(layout.extent_y_m / resolution);
  if (!(wx >= 1 && wy >= 1) || wx * wy > static_cast<double>(max_cells)) {
    throw EngineError(ErrorCode::TooLarge, "layout at this resolution exceeds the cell limit");
  }
  const int w = static_cast<int>(wx);
  const int h = static_cast<int>(wy);
  cv::Mat free_mask(h, w, CV_8U, cv::Scalar(0));
  for (const Roadway& road : layout.roadways) {
    for (std::size_t i = 0; i < road.vertices.size(); ++i) {
      const RoadwayVertex& a = road.vertices[i];
      const double ra = 0.5 * a.width_m / resolution;
      cv::circle(free_mask, to_pixel(a.centre, resolution), static_cast<int>(std::lround(ra * kScale)),
                 cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
      if (i + 1 == road.vertices.size()) break;
      const RoadwayVertex& b = road.vertices[i + 1];
      const double dx = b.centre.x - a.centre.x;
      const double dy = b.centre.y - a.centre.y;
      const double len = std::hypot(dx, dy);
      if (len <= 0.0) continue;
      const double nx = -dy / len, ny = dx / len;  // unit normal
      const double ha = 0.5 * a.width_m, hb = 0.5 * b.width_m;
      const cv::Point quad[4] = {
          to_pixel({a.centre.x + nx * ha, a.centre.y + ny * ha}, resolution),
          to_pixel({b.centre.x + nx * hb, b.centre.y + ny * hb}, resolution),
          to_pixel({b.centre.x - nx * hb, b.centre.y - ny * hb}, resolution),
          to_pixel({a.centre.x - nx * ha, a.centre.y - ny * ha}, resolution)};
      cv::fillConvexPoly(free_mask, quad, 4, cv::Scalar(255), cv::LINE_8, kShift);
    }
  }
  OccupancyGrid grid(w, h, resolution, {0.0, 0.0}, CellState::Occupied, max_cells);
  for (int y = 1; y + 1 < h; ++y) {
    const auto* row = free_mask.ptr<std::uint8_t>(y);
    for (int x = 1; x + 1 < w; ++x) {
      if (row[x] != 0) grid.set({x, y}, CellState::Free);
    }
  }
  grid.compact();
  return grid;
}

}  // namespace drift
