// Ground truth from outside: Boost Graph Library's astar_search on the same grid and step
// costs gives the same optimal cost as our A*, classic and with the width term in g, and
// with the chassis's heading masks (a step only where the footprint fits facing it).
#include <gtest/gtest.h>

#include "engine/global/astar.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "tests/support/bgl_grid_astar.hpp"
#include "tests/support/sanitizer_build.hpp"
#include "engine/nav/random_pairs.hpp"

namespace drift {
namespace {

class AgainstBgl : public ::testing::TestWithParam<const char*> {};

TEST_P(AgainstBgl, SamePathCostOnRandomPairs) {
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + GetParam() + ".yaml"), {});
  const auto pairs = random_pairs(map, test::samples(100), 42);  // 100 in release
  ASSERT_EQ(pairs.size(), static_cast<std::size_t>(test::samples(100)));

  AStar ours(map.traversable(), &map.penalty());
  test::BglGridAStar bgl_classic(map.traversable(), true);
  test::BglGridAStar bgl_width(map.traversable(), true, &map.penalty(), kDefaultWidthLambda);
  AStar oriented(map.traversable(), &map.penalty(), &map.headings());
  test::BglGridAStar bgl_oriented(map.traversable(), true, &map.penalty(), kDefaultWidthLambda, &map.headings());
  SearchParams classic;  // octile, corner rule, no width term
  SearchParams width = improved_search_params();
  for (const auto& [s, g] : pairs) {
    const SearchResult a = ours.search(s, g, classic);
    ASSERT_EQ(a.status, SearchStatus::Found);
    EXPECT_NEAR(a.cost, bgl_classic.search(s, g), 1e-9 * a.cost) << "classic";
    const SearchResult b = ours.search(s, g, width);
    ASSERT_EQ(b.status, SearchStatus::Found);
    EXPECT_NEAR(b.cost, bgl_width.search(s, g), 1e-9 * b.cost) << "width term in g";
    const SearchResult c = oriented.search(s, g, width);
    ASSERT_EQ(c.status, SearchStatus::Found);
    EXPECT_NEAR(c.cost, bgl_oriented.search(s, g), 1e-9 * c.cost) << "heading masks";
  }
}

INSTANTIATE_TEST_SUITE_P(BundledMaps, AgainstBgl, ::testing::Values("demo", "mine_a", "mine_b"));

}  // namespace
}  // namespace drift
