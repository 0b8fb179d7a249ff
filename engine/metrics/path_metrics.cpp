#include "engine/metrics/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/polyline.hpp"

namespace drift {

PathMetrics measure_path(std::span<const Cell> path, const OccupancyGrid& searched,
                         const DistanceField& clearance, const RoadwayWidth& width) {
  PathMetrics m;
  if (path.empty()) return m;
  const double res = searched.resolution();
  double min_clear = std::numeric_limits<double>::infinity();
  double sum_clear = 0.0, sum_offset = 0.0, max_offset = 0.0;
  for (const Cell c : path) {
    const double cl = clearance.at(c);
    min_clear = std::min(min_clear, cl);
    sum_clear += cl;
    const double off = width.centre_offset_at(c);
    sum_offset += off;
    max_offset = std::max(max_offset, off);
  }
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int dx = path[i].x - path[i - 1].x;
    const int dy = path[i].y - path[i - 1].y;
    m.length_m += res * std::sqrt(double(dx * dx + dy * dy));
    if (dx != 0 && dy != 0) {
      const Cell side_a{path[i - 1].x + dx, path[i - 1].y};
      const Cell side_b{path[i - 1].x, path[i - 1].y + dy};
      if (!searched.is_free(side_a) || !searched.is_free(side_b)) ++m.corner_crossings;
    }
    if (i + 1 < path.size()) {
      const int ndx = path[i + 1].x - path[i].x;
      const int ndy = path[i + 1].y - path[i].y;
      if (ndx != dx || ndy != dy) ++m.inflection_points;
    }
  }
  const auto n = static_cast<double>(path.size());
  m.min_clearance_m = min_clear;
  m.mean_clearance_m = sum_clear / n;
  m.mean_centre_offset_m = sum_offset / n;
  m.max_centre_offset_m = max_offset;
  return m;
}

PathMetrics measure_polyline(std::span<const Point2> path, const OccupancyGrid& grid,
                             const DistanceField& clearance, const RoadwayWidth& width) {
  PathMetrics m;
  if (path.empty()) return m;
  m.length_m = route_length(path);
  const int samples = 1 + static_cast<int>(std::ceil(m.length_m / grid.resolution()));
  double min_clear = std::numeric_limits<double>::infinity();
  double sum_clear = 0.0, sum_offset = 0.0, max_offset = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double arc = samples == 1 ? 0.0 : m.length_m * i / (samples - 1);
    const Point2 p = point_along(path, arc);
    double cl = 0.0, off = 0.0;
    if (const std::optional<Cell> c = grid.cell_at(p)) {
      cl = clearance.at(*c);
      off = width.centre_offset_at(*c);
    }
    min_clear = std::min(min_clear, cl);
    sum_clear += cl;
    sum_offset += off;
    max_offset = std::max(max_offset, off);
  }
  m.min_clearance_m = min_clear;
  m.mean_clearance_m = sum_clear / samples;
  m.mean_centre_offset_m = sum_offset / samples;
  m.max_centre_offset_m = max_offset;
  return m;
}

}  // namespace drift
