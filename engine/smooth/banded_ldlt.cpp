#include "engine/smooth/banded_ldlt.hpp"

#include <algorithm>
#include <cmath>

namespace drift {

bool BandedLdlt::factorize(const Band& band) {
  const Eigen::Index n = band.rows();
  const Eigen::Index w = band.cols() - 1;
  l_ = band;
  inv_d_.resize(n);
  double scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) scale = std::max(scale, std::abs(band(i, 0)));
  for (Eigen::Index i = 0; i < n; ++i) {
    // L(i, j) for j = i - w .. i - 1, then D(i).
    for (Eigen::Index d = std::min(w, i); d >= 1; --d) {
      const Eigen::Index j = i - d;
      double v = l_(i, d);
      for (Eigen::Index e = d + 1; e <= std::min(w, i); ++e) {
        // sum over k < j of L(i, k) D(k) L(j, k), with k = i - e and j - k = e - d
        const Eigen::Index k = i - e;
        v -= l_(i, e) * l_(k, 0) * l_(j, e - d);
      }
      l_(i, d) = v * inv_d_[j];
    }
    double diag = l_(i, 0);
    for (Eigen::Index d = 1; d <= std::min(w, i); ++d) diag -= l_(i, d) * l_(i, d) * l_(i - d, 0);
    if (!(diag > 1e-14 * scale)) return false;
    l_(i, 0) = diag;
    inv_d_[i] = 1.0 / diag;
  }
  return true;
}

void BandedLdlt::solve(Eigen::MatrixX2d& rhs) const {
  const Eigen::Index n = l_.rows();
  const Eigen::Index w = l_.cols() - 1;
  double* x = rhs.col(0).data();
  double* y = rhs.col(1).data();
  // Both columns in one pass, and the term on the value just computed subtracted last, so
  // the other products do not wait on it (the substitutions are latency-bound otherwise).
  for (Eigen::Index i = 0; i < n; ++i) {  // L z = b
    const double* li = &l_(i, 0);
    const Eigen::Index top = std::min(w, i);
    double ax = 0.0, ay = 0.0;
    for (Eigen::Index d = 2; d <= top; ++d) {
      ax += li[d] * x[i - d];
      ay += li[d] * y[i - d];
    }
    if (top >= 1) {
      ax += li[1] * x[i - 1];
      ay += li[1] * y[i - 1];
    }
    x[i] -= ax;
    y[i] -= ay;
  }
  for (Eigen::Index i = 0; i < n; ++i) {  // D z' = z
    x[i] *= inv_d_[i];
    y[i] *= inv_d_[i];
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^T out = z'
    const Eigen::Index top = std::min(w, n - 1 - i);
    double ax = 0.0, ay = 0.0;
    for (Eigen::Index d = 2; d <= top; ++d) {
      ax += l_(i + d, d) * x[i + d];
      ay += l_(i + d, d) * y[i + d];
    }
    if (top >= 1) {
      ax += l_(i + 1, 1) * x[i + 1];
      ay += l_(i + 1, 1) * y[i + 1];
    }
    x[i] -= ax;
    y[i] -= ay;
  }
}

}  // namespace drift
