#pragma once
// BSpline: a planar B-spline curve of degree k from its knot vector and control points
// (paper 2.4: C(u) = sum_i N_{i,k}(u) P_i), evaluated with de Boor's algorithm.
#include <vector>

#include "engine/core/geometry.hpp"

namespace drift {

class BSpline {
 public:
  BSpline() = default;
  // Needs degree >= 1, at least degree + 1 control points, knots.size() == control + degree
  // + 1, non-decreasing and finite knots. Throws EngineError(InvalidArgument) otherwise.
  BSpline(int degree, std::vector<double> knots, std::vector<Point2> control);

  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Point2>& control() const { return control_; }
  double u_min() const { return knots_[degree_]; }
  double u_max() const { return knots_[knots_.size() - 1 - degree_]; }

  // u is clamped to [u_min, u_max].
  Point2 evaluate(double u) const;
  // The same, for u rising from one call to the next (sampling along the curve): `span` holds
  // the last call's knot span (start it at -1), and the search for the next starts there.
  Point2 evaluate(double u, int& span) const;
  // The curve of the derivative, of degree k - 1 (a degree-0 spline evaluates to its
  // piecewise-constant control points). Needs degree >= 1.
  BSpline derivative() const;

  // The index s of the knot span [t_s, t_s+1) holding u, degree <= s < control count.
  int span(double u) const;
  // The same, looked for from `from` upwards first (a span at or before u's).
  int span(double u, int from) const;

 private:
  int degree_ = 0;
  std::vector<double> knots_;
  std::vector<Point2> control_;
};

// The k + 1 B-spline basis functions N_{s-k..s, k}(u) that are non-zero on span s.
void basis_functions(const std::vector<double>& knots, int degree, int span, double u, double* out);

}  // namespace drift
