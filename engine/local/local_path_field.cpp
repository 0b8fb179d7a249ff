#include "engine/local/local_path_field.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace drift {

void LocalPathField::build(std::span<const Point2> path, Point2 centre, double half_size, double cell, double far) {
  centre_ = centre;
  far_ = far;
  size_ = std::max(2, static_cast<int>(std::ceil(2.0 * half_size / cell)));
  origin_ = {centre.x - 0.5 * size_ * cell, centre.y - 0.5 * size_ * cell};
  inv_cell_ = 1.0 / cell;
  // Path cells are 0, the rest 255: the transform gives each cell's distance to the path.
  cv::Mat mask(size_, size_, CV_8U, cv::Scalar(255));
  bool any = false;
  auto mark = [&](Point2 p) {
    const int x = static_cast<int>(std::floor((p.x - origin_.x) * inv_cell_));
    const int y = static_cast<int>(std::floor((p.y - origin_.y) * inv_cell_));
    if (x >= 0 && y >= 0 && x < size_ && y < size_) {
      mask.at<std::uint8_t>(y, x) = 0;
      any = true;
    }
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    mark(path[i]);
    if (i + 1 == path.size()) break;
    const double len = std::hypot(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y);
    const int steps = static_cast<int>(len / (0.5 * cell));
    for (int k = 1; k < steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      mark({path[i].x + t * (path[i + 1].x - path[i].x), path[i].y + t * (path[i + 1].y - path[i].y)});
    }
  }
  values_.assign(static_cast<std::size_t>(size_) * size_, static_cast<float>(far));
  if (!any) return;
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (int y = 0; y < size_; ++y) {
    const float* row = dist.ptr<float>(y);
    for (int x = 0; x < size_; ++x) values_[static_cast<std::size_t>(y) * size_ + x] = static_cast<float>(row[x] * cell);
  }
}

}  // namespace drift
