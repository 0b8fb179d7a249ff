#include "engine/grid/squared_distance.hpp"

#include <algorithm>
#include <cmath>

namespace drift {

void SquaredDistance1D::transform(std::span<const std::int64_t> f, std::span<std::int64_t> out) {
  const int n = static_cast<int>(f.size());
  apex_.resize(f.size());
  num_.resize(f.size());
  den_.resize(f.size());
  int k = -1;  // the envelope's last parabola; the first begins at minus infinity
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kFar) continue;
    const std::int64_t lift_q = f[q] + static_cast<std::int64_t>(q) * q;
    while (k >= 0) {
      // Parabola q passes below parabola p from s = num / den on.
      const int p = apex_[k];
      const std::int64_t num = lift_q - (f[p] + static_cast<std::int64_t>(p) * p), den = 2 * static_cast<std::int64_t>(q - p);
      if (k > 0 && num * den_[k] <= num_[k] * den) {
        --k;  // p is below q nowhere
        continue;
      }
      ++k;
      apex_[k] = q, num_[k] = num, den_[k] = den;
      break;
    }
    if (k < 0) k = 0, apex_[0] = q;
  }
  if (k < 0) {
    for (std::int64_t& o : out) o = kFar;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && num_[j + 1] <= static_cast<std::int64_t>(q) * den_[j + 1]) ++j;
    const std::int64_t d = q - apex_[j];
    out[q] = d * d + f[apex_[j]];
  }
}

std::vector<std::int64_t> squared_distances_to_marked(std::span<const std::uint8_t> marks, int width, int height) {
  constexpr std::int64_t far = SquaredDistance1D::kFar;
  const auto w = static_cast<std::size_t>(width);
  // Along each column: the cells to the nearest mark above or below, squared.
  std::vector<std::int64_t> d(w * static_cast<std::size_t>(height), far);
  for (std::size_t x = 0; x < w; ++x) {
    std::int64_t run = far;
    for (int y = 0; y < height; ++y) {
      run = marks[y * w + x] ? 0 : (run == far ? far : run + 1);
      d[y * w + x] = run;
    }
    run = far;
    for (int y = height - 1; y >= 0; --y) {
      run = marks[y * w + x] ? 0 : (run == far ? far : run + 1);
      std::int64_t& v = d[y * w + x];
      v = std::min(v, run);
      if (v != far) v *= v;
    }
  }
  // Along each row.
  SquaredDistance1D rows;
  std::vector<std::int64_t> row(w);
  for (int y = 0; y < height; ++y) {
    const std::span<std::int64_t> here(d.data() + static_cast<std::size_t>(y) * w, w);
    std::copy(here.begin(), here.end(), row.begin());
    rows.transform(row, here);
  }
  return d;
}

float root_of(std::int64_t d2) {
  return d2 < (std::int64_t{1} << 24) ? std::sqrt(static_cast<float>(d2)) : static_cast<float>(std::sqrt(static_cast<double>(d2)));
}

}  // namespace drift
