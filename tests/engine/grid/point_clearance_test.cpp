#include "engine/grid/point_clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

// The definition, by brute force: the distance to the nearest non-free square or the edge.
double brute_clearance(const OccupancyGrid& g, Point2 p) {
  double best = std::min({p.x, p.y, g.width() * g.resolution() - p.x, g.height() * g.resolution() - p.y});
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (g.is_free({x, y})) continue;
      const double x0 = x * g.resolution(), y0 = y * g.resolution();
      const double dx = std::max({x0 - p.x, 0.0, p.x - x0 - g.resolution()});
      const double dy = std::max({y0 - p.y, 0.0, p.y - y0 - g.resolution()});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

TEST(PointClearance, MatchesTheDefinitionEverywhere) {
  const auto m = test::parse_ascii_map({
      "##########",
      "#........#",
      "#..##....#",
      "#........#",
      "#.....#..#",
      "#........#",
      "##########",
  }, 0.5);
  const DistanceField d(m.grid);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, 5.0), uy(0.0, 3.5);
  for (int i = 0; i < 2000; ++i) {
    const Point2 p{ux(rng), uy(rng)};
    const double want = m.grid.is_free_at(p) ? brute_clearance(m.grid, p) : 0.0;
    EXPECT_NEAR(clearance_at(m.grid, d, p, 10.0), want, 1e-9) << p.x << "," << p.y;
    EXPECT_NEAR(clearance_at(m.grid, d, p, 0.3), std::min(want, 0.3), 1e-9);
  }
}

TEST(PointClearance, OutsideTheMapIsZeroAndTheEdgeIsAWall) {
  const OccupancyGrid g(4, 4, 1.0);
  const DistanceField d(g);
  EXPECT_EQ(clearance_at(g, d, {-0.1, 2.0}, 10.0), 0.0);
  EXPECT_NEAR(clearance_at(g, d, {0.3, 2.0}, 10.0), 0.3, 1e-12);
  EXPECT_NEAR(clearance_at(g, d, {2.0, 2.0}, 10.0), 2.0, 1e-12);
}

}  // namespace
}  // namespace drift
