#include "engine/smooth/path_complexity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

TEST(PathComplexity, StraightLineScoresOnlyItsLength) {
  std::vector<Point2> line;
  for (int i = 0; i <= 100; ++i) line.push_back({0.5 * i, 0.0});
  const PathComplexity c = path_complexity(line, {});
  EXPECT_NEAR(c.length, 50.0 / 200.0, 1e-12);
  EXPECT_NEAR(c.curvature, 0.0, 1e-12);
  EXPECT_NEAR(c.fluctuation, 0.0, 1e-9);
  EXPECT_NEAR(c.direction_changes, 0.0, 1e-12);
  EXPECT_NEAR(c.score, 0.2 * 0.25, 1e-9);
}

TEST(PathComplexity, AStaircaseScoresHigherThanALine) {
  std::vector<Point2> stairs, line;
  for (int i = 0; i <= 100; ++i) {
    stairs.push_back({0.1 * ((i + 1) / 2), 0.1 * (i / 2)});
    line.push_back({0.1 * i / std::sqrt(2.0), 0.1 * i / std::sqrt(2.0)});
  }
  const PathComplexity a = path_complexity(stairs, {});
  const PathComplexity b = path_complexity(line, {});
  EXPECT_GT(a.score, b.score + 0.3);
  EXPECT_DOUBLE_EQ(a.direction_changes, 1.0);
  for (double f : {a.length, a.curvature, a.fluctuation, a.direction_changes}) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
}

TEST(PathComplexity, WeightsMustSumToOne) {
  ComplexityWeights w;
  w.length = 0.5;
  EXPECT_THROW(path_complexity(std::vector<Point2>{{0, 0}, {1, 0}, {2, 0}}, w), EngineError);
  w = {};
  w.curvature = -0.1;
  w.length = 0.6;
  EXPECT_THROW(w.validate(), EngineError);
}

}  // namespace
}  // namespace drift
