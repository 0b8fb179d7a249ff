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

float DistanceField::point_clearance(const OccupancyGrid& grid, Point2 p) const {
  if (!grid.contains_point(p)) return 0.0f;
  const Cell c = grid.cell_at(p);
  const float margin = static_cast<float>(resolution_ * std::sqrt(2.0));
  return std::max(0.0f, at(c) - margin);
}

}  // namespace drift
