#include "engine/metrics/path_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace drift {
namespace {

TEST(PathShape, CircleHasItsCurvature) {
  std::vector<Point2> circle;
  for (int i = 0; i <= 2000; ++i) {
    const double a = 2 * 3.14159265358979 * i / 2000;
    circle.push_back({5.0 * std::cos(a), 5.0 * std::sin(a)});
  }
  const PathShape s = measure_shape(circle);
  EXPECT_NEAR(s.length_m, 2 * 3.14159265358979 * 5.0, 1e-3);
  EXPECT_NEAR(s.mean_abs_curvature, 0.2, 0.002);
  EXPECT_NEAR(s.max_curvature, 0.2, 0.002);
  EXPECT_GT(s.sharp_turns, 50);  // 0.2 rad/m is above 10 degrees per metre
}

TEST(PathShape, StraightLineHasNone) {
  const std::vector<Point2> line{{0, 0}, {3, 4}, {6, 8}};
  const PathShape s = measure_shape(line);
  EXPECT_DOUBLE_EQ(s.length_m, 10.0);
  EXPECT_NEAR(s.max_curvature, 0.0, 1e-12);
  EXPECT_EQ(s.sharp_turns, 0);
}

}  // namespace
}  // namespace drift
