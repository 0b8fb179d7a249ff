#include "engine/smooth/banded_ldlt.hpp"

#include <algorithm>
#include <cmath>

namespace drift {

bool BandedLdlt::factorize(const Band& a, const Band& b, double rho) {
  l_ = a + rho * b;  // the one pass over the bands
  switch (l_.cols() - 1) {  // the spline's degrees give w = 2..5: each row's loops unrolled
    case 2: return factorize_rows<2>(2);
    case 3: return factorize_rows<3>(3);
    case 4: return factorize_rows<4>(4);
    case 5: return factorize_rows<5>(5);
    default: return factorize_rows<0>(l_.cols() - 1);
  }
}

template <int W>
bool BandedLdlt::factorize_rows(Eigen::Index w_given) {
  const Eigen::Index n = l_.rows();
  const Eigen::Index w = W > 0 ? W : w_given;
  const Eigen::Index stride = w + 1;
  double* l = l_.data();  // row-major: l[i * stride + d] is L(i, i - d), d = 0 its D(i)
  inv_d_.resize(n);
  double scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) scale = std::max(scale, std::abs(l[i * stride]));
  for (Eigen::Index i = 0; i < n; ++i) {
    double* li = l + i * stride;
    const Eigen::Index top = std::min(w, i);
    // L(i, j) for j = i - w .. i - 1, then D(i).
    for (Eigen::Index d = top; d >= 1; --d) {
      const Eigen::Index j = i - d;
      const double* lj = l + j * stride;
      double v = li[d];
      for (Eigen::Index e = d + 1; e <= top; ++e) {
        // sum over k < j of L(i, k) D(k) L(j, k), with k = i - e and j - k = e - d
        v -= li[e] * l[(i - e) * stride] * lj[e - d];
      }
      li[d] = v * inv_d_[j];
    }
    double diag = li[0];
    for (Eigen::Index d = 1; d <= top; ++d) diag -= li[d] * li[d] * l[(i - d) * stride];
    if (!(diag > 1e-14 * scale)) return false;
    li[0] = diag;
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
