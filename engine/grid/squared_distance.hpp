#pragma once
// The one-dimensional squared distance transform of Felzenszwalb and Huttenlocher ("Distance
// Transforms of Sampled Functions", 2012), in integers: out[q] = min over p of
// (q - p)^2 + f[p]. Run along the rows of a grid of squared distances along its columns, it
// gives each cell's exact squared Euclidean distance to the nearest obstacle cell. The
// envelope's breakpoints are kept as fractions, so nothing is rounded at any size: OpenCV's
// DIST_MASK_PRECISE works in floats and is wrong on rows of more than 4096 cells (their
// squares pass 2^24), as a 2 km level at 0.1 m has (DistanceField's tests show it).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace drift {

class SquaredDistance1D {
 public:
  static constexpr std::int64_t kFar = std::numeric_limits<std::int64_t>::max() / 4;  // no obstacle
  // f[p]: kFar or in [0, 2^40); out.size() == f.size(), at most 2^20. out[q] is kFar when
  // every f[p] is.
  void transform(std::span<const std::int64_t> f, std::span<std::int64_t> out);

 private:
  std::vector<int> apex_;                // the parabolas of the envelope, left to right
  std::vector<std::int64_t> num_, den_;  // where each begins: num_ / den_ (den_ > 0)
};

// The exact squared distance [cells^2] from each cell of a width x height grid (row-major)
// to the nearest cell whose mark is nonzero; SquaredDistance1D::kFar where none is marked.
// Nothing lies beyond the grid's edge.
std::vector<std::int64_t> squared_distances_to_marked(std::span<const std::uint8_t> marks, int width, int height);

// The distance [cells] of an exact squared distance: sqrtf of it below 2^24 (where that is
// what OpenCV's transform gave), in doubles above.
float root_of(std::int64_t d2);

}  // namespace drift
