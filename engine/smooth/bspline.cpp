#include "engine/smooth/bspline.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {

BSpline::BSpline(int degree, std::vector<double> knots, std::vector<Point2> control)
    : degree_(degree), knots_(std::move(knots)), control_(std::move(control)) {
  auto bad = [](const char* what) { throw EngineError(ErrorCode::InvalidArgument, std::string("B-spline: ") + what); };
  if (degree_ < 0 || degree_ > 10) bad("degree must be in 0..10");
  if (control_.size() < static_cast<std::size_t>(degree_) + 1) bad("needs at least degree + 1 control points");
  if (knots_.size() != control_.size() + degree_ + 1) bad("needs control points + degree + 1 knots");
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    if (!std::isfinite(knots_[i])) bad("knots must be finite");
    if (i > 0 && knots_[i] < knots_[i - 1]) bad("knots must be non-decreasing");
  }
  if (!(u_max() > u_min())) bad("the knot vector spans no interval");
  for (const Point2& p : control_) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) bad("control points must be finite");
  }
}

int BSpline::span(double u) const {
  const int n = static_cast<int>(control_.size());
  if (u >= knots_[n]) {
    // The last non-empty span, so u_max evaluates to the curve's end.
    int s = n - 1;
    while (s > degree_ && knots_[s] >= knots_[s + 1]) --s;
    return s;
  }
  if (u <= knots_[degree_]) {
    int s = degree_;
    while (s < n - 1 && knots_[s + 1] <= knots_[degree_]) ++s;
    return s;
  }
  const auto it = std::upper_bound(knots_.begin() + degree_, knots_.begin() + n + 1, u);
  return static_cast<int>(it - knots_.begin()) - 1;
}

int BSpline::span(double u, int from) const {
  const int n = static_cast<int>(control_.size());
  // Interior spans only, a few steps on: the ends and long jumps are span(u)'s.
  if (from >= degree_ && u > knots_[degree_] && u < knots_[n]) {
    for (int s = from; s < n && s < from + 8 && knots_[s] <= u; ++s) {
      if (u < knots_[s + 1]) return s;
    }
  }
  return span(u);
}

Point2 BSpline::evaluate(double u) const {
  int s = -1;
  return evaluate(u, s);
}

Point2 BSpline::evaluate(double u, int& hint) const {
  u = std::clamp(u, u_min(), u_max());
  const int s = hint = span(u, hint);
  // de Boor: repeated convex combinations of the k + 1 active control points.
  Point2 d[11];
  for (int j = 0; j <= degree_; ++j) d[j] = control_[s - degree_ + j];
  for (int r = 1; r <= degree_; ++r) {
    for (int j = degree_; j >= r; --j) {
      const int i = s - degree_ + j;
      const double denom = knots_[i + degree_ - r + 1] - knots_[i];
      const double a = denom > 0.0 ? (u - knots_[i]) / denom : 0.0;
      d[j] = {(1.0 - a) * d[j - 1].x + a * d[j].x, (1.0 - a) * d[j - 1].y + a * d[j].y};
    }
  }
  return d[degree_];
}

BSpline BSpline::derivative() const {
  if (degree_ < 1) throw EngineError(ErrorCode::InvalidArgument, "B-spline: a degree-0 curve has no derivative here");
  std::vector<Point2> q;
  q.reserve(control_.size() - 1);
  for (std::size_t i = 0; i + 1 < control_.size(); ++i) {
    const double dt = knots_[i + degree_ + 1] - knots_[i + 1];
    const double f = dt > 0.0 ? degree_ / dt : 0.0;
    q.push_back({f * (control_[i + 1].x - control_[i].x), f * (control_[i + 1].y - control_[i].y)});
  }
  return BSpline(degree_ - 1, std::vector<double>(knots_.begin() + 1, knots_.end() - 1), std::move(q));
}

void basis_functions(const std::vector<double>& knots, int degree, int span, double u, double* out) {
  // The Cox-de Boor recursion in the triangular form of The NURBS Book, algorithm A2.2.
  double left[11], right[11];
  out[0] = 1.0;
  for (int j = 1; j <= degree; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double denom = right[r + 1] + left[j - r];
      const double temp = denom != 0.0 ? out[r] / denom : 0.0;
      out[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    out[j] = saved;
  }
}

}  // namespace drift
