#include "engine/smooth/spline_fit.hpp"

#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"
#include "engine/smooth/banded_ldlt.hpp"

namespace drift {

namespace {

[[noreturn]] void bad(const std::string& what) {
  throw EngineError(ErrorCode::InvalidArgument, "spline fit: " + what);
}

constexpr double kRelTolerance = 1e-3;  // |residual - s| <= 0.1 % of s
constexpr int kMaxSolves = 80;

}  // namespace

std::vector<double> chord_length_params(std::span<const Point2> points) {
  std::vector<double> u(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) {
    u[i] = u[i - 1] + std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
  }
  const double total = u.empty() ? 0.0 : u.back();
  if (total > 0.0) {
    for (double& v : u) v /= total;
  }
  if (!u.empty()) u.back() = 1.0;
  return u;
}

SplineFit fit_smoothing_spline(std::span<const Point2> points, int degree, double s, std::span<const double> weights,
                               double rho_hint) {
  const int m = static_cast<int>(points.size());
  if (degree < 1 || degree > 5) bad("degree must be in 1..5, got " + std::to_string(degree));
  if (m < degree + 1) bad("needs at least degree + 1 = " + std::to_string(degree + 1) + " points");
  if (!std::isfinite(s) || s < 0.0) bad("s must be a finite number >= 0");
  if (!weights.empty() && static_cast<int>(weights.size()) != m) bad("needs one weight per point");
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y)) bad("points must be finite");
    if (i > 0 && points[i] == points[i - 1]) bad("consecutive points must differ");
    if (!weights.empty() && !(weights[i] > 0.0 && std::isfinite(weights[i]))) bad("weights must be positive and finite");
  }
  const int k = degree;
  const int n = m;  // one control point per data point
  SplineFit fit;
  fit.params = chord_length_params(points);
  const std::vector<double>& u = fit.params;

  std::vector<double> knots(static_cast<std::size_t>(n + k + 1), 0.0);
  for (int j = n; j <= n + k; ++j) knots[j] = 1.0;
  for (int j = 1; j <= n - k - 1; ++j) {
    double sum = 0.0;
    for (int i = j; i < j + k; ++i) sum += u[i];
    knots[j + k] = sum / k;
  }

  // The collocation matrix B (m x n) has k + 1 consecutive non-zeros a row, from first[i].
  std::vector<int> first(static_cast<std::size_t>(m));
  std::vector<double> basis(static_cast<std::size_t>(m) * (k + 1));
  {
    const BSpline shape(k, knots, std::vector<Point2>(n));
    int sp = -1;
    for (int i = 0; i < m; ++i) {
      sp = shape.span(u[i], sp);
      first[i] = sp - k;
      basis_functions(knots, k, sp, u[i], &basis[static_cast<std::size_t>(i) * (k + 1)]);
    }
  }
  std::vector<double> w2(static_cast<std::size_t>(m), 1.0);
  for (int i = 0; i < m && !weights.empty(); ++i) w2[i] = weights[i] * weights[i];

  // Unknowns: the interior control points c_1 .. c_{n-2} (row j holds c_{j+1}); the first
  // and last control points are the path's endpoints.
  const int free_count = n - 2;
  std::vector<Point2> control(static_cast<std::size_t>(n));
  control.front() = points.front();
  control.back() = points.back();
  auto residual_of = [&]() {
    double r = 0.0;
    for (int i = 0; i < m; ++i) {
      double x = 0.0, y = 0.0;
      for (int j = 0; j <= k; ++j) {
        const double b = basis[static_cast<std::size_t>(i) * (k + 1) + j];
        x += b * control[first[i] + j].x;
        y += b * control[first[i] + j].y;
      }
      r += w2[i] * ((points[i].x - x) * (points[i].x - x) + (points[i].y - y) * (points[i].y - y));
    }
    return r;
  };
  if (free_count == 0) {
    fit.residual = residual_of();
    fit.reached_s = fit.residual <= s || s == 0.0;
    fit.curve = BSpline(k, std::move(knots), std::move(control));
    return fit;
  }

  // Normal equations in band form (half bandwidth max(k, 2)): B^T W B from the data and
  // D^T D from the second differences of all control points, each with its right-hand side
  // from the fixed endpoints moved over.
  const int w = std::max(k, 2);
  BandedLdlt::Band a_data = BandedLdlt::Band::Zero(free_count, w + 1);
  BandedLdlt::Band a_pen = BandedLdlt::Band::Zero(free_count, w + 1);
  Eigen::MatrixX2d rhs_data = Eigen::MatrixX2d::Zero(free_count, 2);
  Eigen::MatrixX2d rhs_pen = Eigen::MatrixX2d::Zero(free_count, 2);
  auto fixed_point = [&](int c) { return c == 0 ? points.front() : points.back(); };
  for (int i = 0; i < m; ++i) {
    const double* bi = &basis[static_cast<std::size_t>(i) * (k + 1)];
    // The data point less the endpoints' share of it.
    double px = points[i].x, py = points[i].y;
    for (int j = 0; j <= k; ++j) {
      const int c = first[i] + j;
      if (c == 0 || c == n - 1) {
        px -= bi[j] * fixed_point(c).x;
        py -= bi[j] * fixed_point(c).y;
      }
    }
    for (int a = 0; a <= k; ++a) {
      const int ca = first[i] + a;
      if (ca == 0 || ca == n - 1) continue;
      rhs_data(ca - 1, 0) += w2[i] * bi[a] * px;
      rhs_data(ca - 1, 1) += w2[i] * bi[a] * py;
      for (int b = 0; b <= a; ++b) {
        const int cb = first[i] + b;
        if (cb == 0 || cb == n - 1) continue;
        a_data(ca - 1, ca - cb) += w2[i] * bi[a] * bi[b];
      }
    }
  }
  for (int r = 0; r + 2 < n; ++r) {
    const int cols[3] = {r, r + 1, r + 2};
    const double coef[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a) {
      if (cols[a] == 0 || cols[a] == n - 1) continue;
      for (int b = 0; b < 3; ++b) {
        if (cols[b] == 0 || cols[b] == n - 1) {
          rhs_pen(cols[a] - 1, 0) -= coef[a] * coef[b] * fixed_point(cols[b]).x;
          rhs_pen(cols[a] - 1, 1) -= coef[a] * coef[b] * fixed_point(cols[b]).y;
        } else if (cols[b] <= cols[a]) {
          a_pen(cols[a] - 1, cols[a] - cols[b]) += coef[a] * coef[b];
        }
      }
    }
  }

  BandedLdlt solver;
  Eigen::MatrixX2d c_free(free_count, 2);
  double solved = -1.0;  // the rho the control points are of
  auto solve_at = [&](double rho) {
    ++fit.iterations;
    solved = rho;
    if (!solver.factorize(a_data, a_pen, rho)) bad("the linear system is singular");
    c_free = rhs_data + rho * rhs_pen;
    solver.solve(c_free);
    if (!c_free.allFinite()) bad("the linear system is singular");
    for (int j = 0; j < free_count; ++j) control[j + 1] = {c_free(j, 0), c_free(j, 1)};
    return residual_of();
  };

  double rho = 0.0;
  double r = 0.0;
  if (s == 0.0) {
    r = solve_at(0.0);
  } else {
    // Bracket s between a rho whose residual is below s and one above it, stepping by 10
    // from the hint; give the smoothest fit when even the largest rho stays below s. With no
    // hint, from 1e5: the middle of the rho found over the test suite's 653 fits (1e4 to 1e7
    // for most; 7.7 solves a fit from 1e3, against 1.27e5 on the 0.1 m level's 35 k points).
    double lo = 0.0, hi = 0.0, r_lo = 0.0, r_hi = 0.0;
    double at = rho_hint > 0.0 && std::isfinite(rho_hint) ? rho_hint : 1e5;
    double r_at = solve_at(at);
    if (r_at < s) {
      lo = at;
      r_lo = r_at;
      hi = at;
      r_hi = r_at;
      while (r_hi < s && hi < 1e10) {
        lo = hi;
        r_lo = r_hi;
        hi *= 10.0;
        r_hi = solve_at(hi);
      }
    } else {
      hi = at;
      r_hi = r_at;
      lo = at;
      r_lo = r_at;
      while (r_lo > s && lo > 1e-8) {
        hi = lo;
        r_hi = r_lo;
        lo /= 10.0;
        r_lo = solve_at(lo);
      }
    }
    if (r_hi < s) {
      rho = hi;
      r = r_hi;
      fit.reached_s = false;
    } else if (r_lo > s) {
      rho = 0.0;  // s is below what even a near-interpolation leaves: interpolate
      r = solve_at(0.0);
    } else {
      // Illinois-style regula falsi on log rho against log residual.
      double x_lo = std::log(lo), x_hi = std::log(hi);
      double f_lo = std::log(std::max(r_lo, 1e-300)) - std::log(s), f_hi = std::log(r_hi) - std::log(s);
      int side = 0;
      rho = hi;
      r = r_hi;
      if (std::abs(r_lo - s) < std::abs(r_hi - s)) {
        rho = lo;
        r = r_lo;  // solved again below only if no other rho is tried
      }
      while (std::abs(r - s) > kRelTolerance * s && fit.iterations < kMaxSolves) {
        double x = x_hi - f_hi * (x_hi - x_lo) / (f_hi - f_lo);
        if (!(x > x_lo && x < x_hi)) x = 0.5 * (x_lo + x_hi);
        rho = std::exp(x);
        r = solve_at(rho);
        const double f = std::log(std::max(r, 1e-300)) - std::log(s);
        if (f > 0) {
          x_hi = x;
          f_hi = f;
          if (side == 1) f_lo *= 0.5;
          side = 1;
        } else {
          x_lo = x;
          f_lo = f;
          if (side == -1) f_hi *= 0.5;
          side = -1;
        }
      }
    }
  }
  // The control points must be rho's: the last solve may have been of the bracket's other
  // end.
  if (solved != rho) r = solve_at(rho);
  fit.rho = rho;
  fit.residual = r;
  fit.curve = BSpline(k, std::move(knots), std::move(control));
  return fit;
}

}  // namespace drift
