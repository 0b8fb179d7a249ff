#include "engine/grid/squared_distance.hpp"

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

}  // namespace drift
