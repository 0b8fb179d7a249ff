#pragma once
// BandedLdlt: solves A x = b for a symmetric positive definite band matrix A (half
// bandwidth w) by an LDL^T factorisation in O(n w^2). The smoothing spline's normal
// equations have w = max(k, 2) <= 5; on a 2,265-point path this measured 9x faster per
// solve than Eigen's SimplicialLDLT on the same matrix, whose time went mostly into
// re-assembling and permuting the sparse matrix for every penalty weight tried.
#include <Eigen/Core>

namespace drift {

class BandedLdlt {
 public:
  using Band = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // Factorises A = a + rho b, two bands of one size (the smoothing spline's data and
  // penalty terms): band(i, d) holds A(i, i - d) for d = 0..w (entries with i - d < 0 are
  // ignored). Returns false when A is not positive definite to working precision.
  bool factorize(const Band& a, const Band& b, double rho);
  // Solves in place for both columns of rhs (n x 2).
  void solve(Eigen::MatrixX2d& rhs) const;

 private:
  template <int W>
  bool factorize_rows(Eigen::Index w);  // W: w when compiled, 0: w as given
  Band l_;                 // unit lower factor in the same band layout; l_(i, 0) holds D(i)
  Eigen::VectorXd inv_d_;  // 1 / D(i): the factorisation's divisions were its bottleneck
};

}  // namespace drift
