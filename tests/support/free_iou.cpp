#include "tests/support/free_iou.hpp"

#include <cstdio>

namespace drift::test {

FreeOverlap free_overlap(const OccupancyGrid& truth, const OccupancyGrid& got) {
  FreeOverlap o;
  for (int y = 0; y < truth.height(); ++y) {
    for (int x = 0; x < truth.width(); ++x) {
      const Point2 p = truth.centre_of({x, y});
      const bool a = truth.is_free({x, y});
      const bool b = got.is_free_at(p);
      o.both += a && b;
      o.truth_only += a && !b;
      o.imported_only += !a && b;
    }
  }
  // Imported free cells beyond the truth grid, in truth cells.
  const double scale = (got.resolution() * got.resolution()) / (truth.resolution() * truth.resolution());
  double outside = 0.0;
  for (int y = 0; y < got.height(); ++y) {
    for (int x = 0; x < got.width(); ++x) {
      if (got.is_free({x, y}) && !truth.contains_point(got.centre_of({x, y}))) outside += scale;
    }
  }
  o.imported_only += static_cast<long long>(outside + 0.5);
  return o;
}

double free_iou(const OccupancyGrid& truth, const OccupancyGrid& got) {
  const FreeOverlap o = free_overlap(truth, got);
  std::printf("[ numbers  ] free cells: %lld in both, %lld only in the truth, %lld only imported; IoU %.4f\n", o.both, o.truth_only,
              o.imported_only, o.iou());
  return o.iou();
}

}  // namespace drift::test
