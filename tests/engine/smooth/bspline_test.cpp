#include "engine/smooth/bspline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

TEST(BSpline, ClampedCubicIsABezierCurve) {
  // Knots 0000 1111: the Bernstein form of a cubic Bezier curve.
  const std::vector<Point2> p{{0, 0}, {1, 2}, {3, 2}, {4, 0}};
  const BSpline c(3, {0, 0, 0, 0, 1, 1, 1, 1}, p);
  for (double u : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    const double a = (1 - u) * (1 - u) * (1 - u), b = 3 * u * (1 - u) * (1 - u), cc = 3 * u * u * (1 - u), d = u * u * u;
    const Point2 q = c.evaluate(u);
    EXPECT_NEAR(q.x, a * p[0].x + b * p[1].x + cc * p[2].x + d * p[3].x, 1e-12);
    EXPECT_NEAR(q.y, a * p[0].y + b * p[1].y + cc * p[2].y + d * p[3].y, 1e-12);
  }
}

TEST(BSpline, DerivativeMatchesFiniteDifferences) {
  const BSpline c(4, {0, 0, 0, 0, 0, 0.3, 0.5, 1, 1, 1, 1, 1},
                  {{0, 0}, {1, 3}, {2, -1}, {4, 2}, {5, 5}, {7, 1}, {8, 0}});
  const BSpline d = c.derivative();
  EXPECT_EQ(d.degree(), 3);
  for (double u : {0.1, 0.35, 0.6, 0.95}) {
    const double h = 1e-6;
    const Point2 a = c.evaluate(u + h), b = c.evaluate(u - h);
    EXPECT_NEAR(d.evaluate(u).x, (a.x - b.x) / (2 * h), 1e-5);
    EXPECT_NEAR(d.evaluate(u).y, (a.y - b.y) / (2 * h), 1e-5);
  }
}

TEST(BSpline, BasisFunctionsSumToOne) {
  const std::vector<double> knots{0, 0, 0, 0, 0.2, 0.4, 0.7, 1, 1, 1, 1};
  double n[4];
  const BSpline shape(3, knots, std::vector<Point2>(7));
  for (double u = 0.0; u <= 1.0; u += 0.05) {
    basis_functions(knots, 3, shape.span(u), u, n);
    EXPECT_NEAR(n[0] + n[1] + n[2] + n[3], 1.0, 1e-12);
  }
}

TEST(BSpline, RejectsInconsistentInput) {
  EXPECT_THROW(BSpline(3, {0, 0, 0, 0, 1, 1, 1}, {{0, 0}, {1, 1}, {2, 2}, {3, 3}}), EngineError);  // knots
  EXPECT_THROW(BSpline(3, {0, 0, 0, 1, 1, 1}, {{0, 0}, {1, 1}}), EngineError);                     // too few
  EXPECT_THROW(BSpline(1, {0, 1, 0.5, 1}, {{0, 0}, {1, 1}}), EngineError);                          // decreasing
  EXPECT_THROW(BSpline(1, {0, 0, 1, 1}, {{0, 0}, {std::nan(""), 1}}), EngineError);
}

}  // namespace
}  // namespace drift
