#include "engine/local/local_path_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/grid/squared_distance.hpp"

namespace drift {

void LocalPathField::build(std::span<const Point2> path, Point2 centre, double half_size, double cell, double far) {
  centre_ = centre;
  far_ = far;
  size_ = std::max(2, static_cast<int>(std::ceil(2.0 * half_size / cell)));
  origin_ = {centre.x - 0.5 * size_ * cell, centre.y - 0.5 * size_ * cell};
  inv_cell_ = 1.0 / cell;
  // Path cells are marked: the transform gives each cell's distance to the path.
  std::vector<std::uint8_t> marks(static_cast<std::size_t>(size_) * size_, 0);
  bool any = false;
  auto mark = [&](Point2 p) {
    const int x = static_cast<int>(std::floor((p.x - origin_.x) * inv_cell_));
    const int y = static_cast<int>(std::floor((p.y - origin_.y) * inv_cell_));
    if (x >= 0 && y >= 0 && x < size_ && y < size_) {
      marks[static_cast<std::size_t>(y) * size_ + x] = 1;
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
  const std::vector<std::int64_t> d2 = squared_distances_to_marked(marks, size_, size_);
  for (std::size_t k = 0; k < d2.size(); ++k) values_[k] = static_cast<float>(root_of(d2[k]) * cell);
}

}  // namespace drift
