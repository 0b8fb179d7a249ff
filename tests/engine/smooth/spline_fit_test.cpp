#include "engine/smooth/spline_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

std::vector<Point2> noisy_curve(int m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<Point2> p;
  for (int i = 0; i < m; ++i) {
    const double t = 10.0 * i / (m - 1);
    p.push_back({t + noise(rng), std::sin(t) * 2.0 + noise(rng)});
  }
  return p;
}

double residual(const SplineFit& f, const std::vector<Point2>& p) {
  double r = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point2 c = f.curve.evaluate(f.params[i]);
    r += std::pow(c.x - p[i].x, 2) + std::pow(c.y - p[i].y, 2);
  }
  return r;
}

TEST(SplineFit, ResidualMeetsSWithinHalfAPercent) {
  const auto p = noisy_curve(200, 1);
  for (int k : {3, 4, 5}) {
    for (double s : {0.05, 0.5, 2.0}) {
      const SplineFit f = fit_smoothing_spline(p, k, s);
      ASSERT_TRUE(f.reached_s) << "k " << k << " s " << s;
      // Recomputed from the curve itself, not taken from the fit's own figure.
      EXPECT_NEAR(residual(f, p), s, 0.005 * s) << "k " << k << " s " << s;
    }
  }
}

TEST(SplineFit, ZeroSInterpolatesEveryPoint) {
  const auto p = noisy_curve(60, 2);
  for (int k : {3, 4, 5}) {
    const SplineFit f = fit_smoothing_spline(p, k, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Point2 c = f.curve.evaluate(f.params[i]);
      EXPECT_NEAR(c.x, p[i].x, 1e-7);
      EXPECT_NEAR(c.y, p[i].y, 1e-7);
    }
  }
}

TEST(SplineFit, StartsAndEndsExactlyAtTheEndpoints) {
  const auto p = noisy_curve(100, 3);
  const SplineFit f = fit_smoothing_spline(p, 4, 3.0);
  EXPECT_EQ(f.curve.evaluate(0.0), p.front());
  EXPECT_EQ(f.curve.evaluate(1.0), p.back());
}

TEST(SplineFit, ContinuousUpToOrderKMinusOneAtEveryKnot) {
  const auto p = noisy_curve(40, 4);
  const double h = 1e-7;
  auto norm = [](Point2 v) { return std::hypot(v.x, v.y); };
  for (int k : {3, 4, 5}) {
    const SplineFit f = fit_smoothing_spline(p, k, 0.2);
    std::vector<BSpline> derivs{f.curve};
    for (int r = 1; r <= k; ++r) derivs.push_back(derivs.back().derivative());
    const auto& t = f.curve.knots();
    double largest_kth_jump = 0.0;
    for (std::size_t j = k + 1; j + k + 1 < t.size(); ++j) {
      const double u = t[j];
      for (int r = 0; r < k; ++r) {
        const Point2 left = derivs[r].evaluate(u - h), right = derivs[r].evaluate(u + h);
        // Across 2h a continuous derivative moves by at most 2h times the next one.
        const double slope = std::max(norm(derivs[r + 1].evaluate(u - h)), norm(derivs[r + 1].evaluate(u + h)));
        const double tol = 2.2 * h * slope + 1e-9 * (1.0 + norm(left));
        EXPECT_LE(norm({left.x - right.x, left.y - right.y}), tol) << "k " << k << " order " << r << " knot " << j;
      }
      const Point2 a = derivs[k].evaluate(u - h), b = derivs[k].evaluate(u + h);
      largest_kth_jump = std::max(largest_kth_jump, norm({a.x - b.x, a.y - b.y}) / (1.0 + norm(a)));
    }
    // The k-th derivative is piecewise constant and does jump: the check above would see it.
    EXPECT_GT(largest_kth_jump, 1e-3) << "k " << k;
  }
}

TEST(SplineFit, LargeSGivesTheSmoothestFitBelowS) {
  const auto p = noisy_curve(50, 5);
  const SplineFit f = fit_smoothing_spline(p, 3, 1e6);
  EXPECT_FALSE(f.reached_s);
  EXPECT_LT(f.residual, 1e6);
}

TEST(SplineFit, BadInputIsRejected) {
  const std::vector<Point2> ok{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 0}};
  EXPECT_THROW(fit_smoothing_spline(ok, 6, 0.1), EngineError);
  EXPECT_THROW(fit_smoothing_spline(ok, 3, -1.0), EngineError);
  EXPECT_THROW(fit_smoothing_spline(ok, 3, std::nan("")), EngineError);
  EXPECT_THROW(fit_smoothing_spline(std::vector<Point2>{{0, 0}, {1, 1}, {2, 2}}, 3, 0.1), EngineError);
  EXPECT_THROW(fit_smoothing_spline(std::vector<Point2>{{0, 0}, {1, 1}, {1, 1}, {2, 2}, {3, 3}}, 3, 0.1), EngineError);
  EXPECT_THROW(fit_smoothing_spline(std::vector<Point2>{{0, 0}, {1, 1}, {std::nan(""), 2}, {3, 3}, {4, 4}}, 3, 0.1),
               EngineError);
  const std::vector<double> bad_w{1, 1, 0, 1, 1};
  EXPECT_THROW(fit_smoothing_spline(ok, 3, 0.1, bad_w), EngineError);
}

}  // namespace
}  // namespace drift
