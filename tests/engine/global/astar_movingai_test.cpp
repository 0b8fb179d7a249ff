// Ground truth from outside: every scenario of the Moving AI benchmark maps must be solved
// at its published optimal length (8-connected, sqrt 2 diagonals, no corner cutting); under a
// sanitizer, a sample spread over each scenario file.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/global/astar.hpp"
#include "engine/grid/movingai_io.hpp"
#include "tests/support/sanitizer_build.hpp"

namespace drift {
namespace {

class MovingAiBenchmark : public ::testing::TestWithParam<const char*> {};

TEST_P(MovingAiBenchmark, EveryScenarioAtItsPublishedOptimalLength) {
  const std::string dir = std::string(DRIFT_SHARED_DATA_DIR) + "/movingai/";
  const std::string map = GetParam();
  const OccupancyGrid grid = read_movingai_map(dir + map);
  const auto scenarios = read_movingai_scenarios(dir + map + ".scen");
  ASSERT_GT(scenarios.size(), 100u);
  AStar astar(grid);
  SearchParams p;
  p.heuristic = Heuristic::Octile;
  p.corner_rule = true;
  // Every scenario in release; under a sanitizer, a sample spread over the file.
  const int n = static_cast<int>(scenarios.size()), checked = test::samples(n);
  int matched = 0;
  for (int i = 0; i < checked; ++i) {
    const auto& s = scenarios[static_cast<std::size_t>(static_cast<long long>(i) * n / checked)];
    const SearchResult r = astar.search(s.start, s.goal, p);
    const double tolerance = std::max(1e-4, s.printed_precision + 1e-5);
    ASSERT_EQ(r.status, SearchStatus::Found) << s.start.x << "," << s.start.y;
    EXPECT_NEAR(r.length_m, s.optimal_length, tolerance)
        << map << " from (" << s.start.x << "," << s.start.y << ") to (" << s.goal.x << "," << s.goal.y << ")";
    matched += std::abs(r.length_m - s.optimal_length) <= tolerance;
  }
  EXPECT_EQ(matched, checked);
}

TEST_P(MovingAiBenchmark, EuclideanHeuristicAgreesOnASample) {
  const std::string dir = std::string(DRIFT_SHARED_DATA_DIR) + "/movingai/";
  const std::string map = GetParam();
  const OccupancyGrid grid = read_movingai_map(dir + map);
  const auto scenarios = read_movingai_scenarios(dir + map + ".scen");
  AStar astar(grid);
  SearchParams p;
  p.heuristic = Heuristic::Euclidean;
  for (std::size_t i = 0; i < scenarios.size(); i += 37) {
    const auto& s = scenarios[i];
    EXPECT_NEAR(astar.search(s.start, s.goal, p).length_m, s.optimal_length,
                std::max(1e-4, s.printed_precision + 1e-5));
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, MovingAiBenchmark,
                         ::testing::Values("arena.map", "den312d.map", "Berlin_0_256.map", "random512-10-0.map"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace drift
