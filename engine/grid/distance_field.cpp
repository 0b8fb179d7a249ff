#include "engine/grid/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace drift {

DistanceField::DistanceField(const OccupancyGrid& grid)
    : width_(grid.width()), height_(grid.height()), resolution_(grid.resolution()) {
  // One ring of obstacle around the map: the robot can never leave it.
  cv::Mat free_mask(height_ + 2, width_ + 2, CV_8U, cv::Scalar(0));
  for (int y = 0; y < height_; ++y) {
    auto* row = free_mask.ptr<std::uint8_t>(y + 1);
    for (int x = 0; x < width_; ++x) {
      row[x + 1] = grid.at({x, y}) == CellState::Free ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  values_.resize(static_cast<std::size_t>(width_) * height_);
  const auto res = static_cast<float>(resolution_);
  for (int y = 0; y < height_; ++y) {
    const float* row = dist.ptr<float>(y + 1);
    for (int x = 0; x < width_; ++x) {
      values_[static_cast<std::size_t>(y) * width_ + x] = row[x + 1] * res;
    }
  }
}

OccupancyGrid::CellBox DistanceField::add_blocked_cells(const std::vector<Cell>& cells, double reach) {
  if (cells.empty()) return {0, 0, -1, -1};
  int x0 = cells[0].x, x1 = x0, y0 = cells[0].y, y1 = y0;
  for (const Cell c : cells) {
    x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
  }
  const int r = static_cast<int>(std::ceil(reach / resolution_)) + 1;
  x0 = std::max(0, x0 - r), y0 = std::max(0, y0 - r);
  x1 = std::min(width_ - 1, x1 + r), y1 = std::min(height_ - 1, y1 + r);
  // The distance transform of the window with only the new cells as obstacles.
  cv::Mat mask(y1 - y0 + 1, x1 - x0 + 1, CV_8U, cv::Scalar(255));
  for (const Cell c : cells) {
    if (c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1) mask.at<std::uint8_t>(c.y - y0, c.x - x0) = 0;
  }
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const auto res = static_cast<float>(resolution_);
  for (int y = y0; y <= y1; ++y) {
    const float* row = dist.ptr<float>(y - y0);
    float* out = &values_[static_cast<std::size_t>(y) * width_];
    for (int x = x0; x <= x1; ++x) out[x] = std::min(out[x], row[x - x0] * res);
  }
  return {x0, y0, x1, y1};
}

float DistanceField::point_clearance(const OccupancyGrid& grid, Point2 p) const {
  const std::optional<Cell> c = grid.cell_at(p);
  if (!c) return 0.0f;
  const float margin = static_cast<float>(resolution_ * std::sqrt(2.0));
  return std::max(0.0f, at(*c) - margin);
}

}  // namespace drift
