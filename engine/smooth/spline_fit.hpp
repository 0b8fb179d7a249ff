#pragma once
// A parametric smoothing spline through planar points, with FITPACK's meaning of the
// smoothing factor s (the one scipy.interpolate.splprep uses): with chord-length parameters
// u_i in [0, 1], the curve C satisfies sum_i w_i^2 |P_i - C(u_i)|^2 <= s, equal to s within
// 0.1 % whenever the fit is not exact; s = 0 interpolates.
//
// How it is built:
// - knots: clamped (k + 1 at each end); one control point per data point, the interior knots
//   at averages of k consecutive parameters (de Boor), which makes interpolation well posed;
// - the ends are fixed: C(0) = P_0 and C(1) = P_last;
// - the interior control points minimise the weighted residual plus rho times the squared
//   second differences of the control points (a P-spline penalty), solved by a banded LDLT;
// - rho is found by a bracketed secant search on log rho so the residual matches s (each
//   trial one banded LDL^T solve); when even
//   rho -> infinity (control points on a line) leaves a residual below s, that fit is
//   returned and `exact` is false with residual < s.
#include <span>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/smooth/bspline.hpp"

namespace drift {

struct SplineFit {
  BSpline curve;
  std::vector<double> params;  // u_i of each input point
  double residual = 0.0;       // sum_i w_i^2 |P_i - C(u_i)|^2 [m^2]
  double rho = 0.0;            // the penalty weight found
  bool reached_s = true;       // false when the smoothest fit still has residual < s
  int iterations = 0;          // linear solves used
};

// points: at least degree + 1, finite, no two consecutive equal. weights: empty (all 1) or
// one positive finite value per point. degree in 1..5, s >= 0 and finite. rho_hint: where
// to start looking for rho (a previous fit's rho speeds up a refit); 0 = a default.
// Throws EngineError(InvalidArgument) naming the problem.
SplineFit fit_smoothing_spline(std::span<const Point2> points, int degree, double s,
                               std::span<const double> weights = {}, double rho_hint = 0.0);

// Chord-length parameters in [0, 1].
std::vector<double> chord_length_params(std::span<const Point2> points);

}  // namespace drift
