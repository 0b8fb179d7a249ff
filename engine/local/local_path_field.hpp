#pragma once
// LocalPathField: the distance [m] to the global path in a square window around the robot,
// for the DWA's deviation term (paper 3.3), so each trajectory point costs one lookup. The
// window covers everything a trajectory can reach; outside it the distance reads as `far`.
#include <span>
#include <vector>

#include "engine/core/geometry.hpp"

namespace drift {

class LocalPathField {
 public:
  // half_size [m] of the window around centre, cell size [m]; path points [m].
  void build(std::span<const Point2> path, Point2 centre, double half_size, double cell, double far);
  double distance(Point2 p) const {
    const int x = static_cast<int>((p.x - origin_.x) * inv_cell_);
    const int y = static_cast<int>((p.y - origin_.y) * inv_cell_);
    if (p.x < origin_.x || p.y < origin_.y || x >= size_ || y >= size_) return far_;
    return values_[static_cast<std::size_t>(y) * size_ + x];
  }
  bool empty() const { return values_.empty(); }
  Point2 centre() const { return centre_; }

 private:
  Point2 origin_, centre_;
  double inv_cell_ = 1.0;
  double far_ = 1e9;
  int size_ = 0;
  std::vector<float> values_;
};

}  // namespace drift
