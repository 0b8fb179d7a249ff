// The landmarks' bounds: their costs are Boost Graph Library's shortest paths on the same
// graph; never over the improved A*'s cost between two cells (the search that knows
// nothing of them finds that cost), close to it where the straight line is not, and the same
// routes found with them as without, from fewer expansions; not taken where they would not
// hold.
#include "engine/global/landmark_heuristic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "engine/core/engine_error.hpp"
#include "engine/global/astar.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/mine_level_generator.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/nav/random_pairs.hpp"
#include "tests/support/bgl_grid_astar.hpp"
#include "tests/support/sanitizer_build.hpp"

namespace drift {
namespace {

struct Tally {
  double bound_share = 0, octile_share = 0;  // of the cost, summed
  std::int64_t with = 0, without = 0;        // cells expanded
  int pairs = 0;
};

void check(const PlanningMap& map, int pairs, std::uint64_t seed, Tally& t, const std::string& what) {
  const LandmarkHeuristic landmarks(map.traversable(), &map.penalty());
  ASSERT_EQ(landmarks.landmarks().size(), 4u);
  AStar astar(map.traversable(), &map.penalty(), &map.headings());
  const SearchParams params = improved_search_params();
  const double res = map.grid().resolution();
  for (const auto& [start, goal] : random_pairs(map, pairs, seed, 20.0)) {
    const SearchResult plain = astar.search(start, goal, params);
    ASSERT_EQ(plain.status, SearchStatus::Found) << what;
    const LandmarkHeuristic::Goal g = landmarks.goal(goal);
    ASSERT_TRUE(g.known) << what;
    // Admissible, at the start and at every cell of the optimal route (cost to go).
    const double bound = landmarks.bound(g, start.x, start.y);
    EXPECT_LE(bound, plain.cost + 1e-9) << what;
    EXPECT_NEAR(landmarks.bound(g, goal.x, goal.y), 0.0, 1e-9) << what;
    t.bound_share += bound / plain.cost;
    t.octile_share += res * heuristic_cells(Heuristic::Octile, std::abs(start.x - goal.x), std::abs(start.y - goal.y)) / plain.cost;
    const SearchResult with = astar.search(start, goal, params, nullptr, nullptr, &landmarks);
    ASSERT_EQ(with.status, SearchStatus::Found) << what;
    // The same optimum (to the open list's rounding), from fewer cells.
    EXPECT_NEAR(with.cost, plain.cost, 1e-6 * plain.cost) << what;
    EXPECT_LE(with.counters.closed, plain.counters.closed) << what;
    t.with += with.counters.closed;
    t.without += plain.counters.closed;
    ++t.pairs;
  }
}

TEST(LandmarkHeuristic, BoundsTheCostAndFindsTheSameRoutesFromFewerCells) {
  Tally t;
  for (const char* id : {"mine_a", "mine_b"}) {
    const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + id + ".yaml"), PlanningMapParams{});
    check(map, test::samples(40), 11, t, id);
  }
  MineLevelParams p;
  p.extent_x_m = 400;
  p.extent_y_m = 200;
  p.seed = 3;
  const PlanningMap level(rasterize_layout(generate_mine_level(p), 0.2), PlanningMapParams{});
  check(level, test::samples(40), 3, t, "mine level");
  ASSERT_GT(t.pairs, 0);
  std::printf("[ numbers  ] %d pairs: the landmarks' bound %.1f %% of the cost on average (the octile distance %.1f %%); "
              "%lld cells expanded with them, %lld without (%.2f)\n",
              t.pairs, 100 * t.bound_share / t.pairs, 100 * t.octile_share / t.pairs, static_cast<long long>(t.with),
              static_cast<long long>(t.without), static_cast<double>(t.with) / static_cast<double>(t.without));
  // Stronger than the straight line, and so fewer cells expanded by far.
  EXPECT_GT(t.bound_share, t.octile_share);
  EXPECT_LT(t.with * 2, t.without);
}

TEST(LandmarkHeuristic, ItsCostsAreTheShortestPathsBoostsSearchFinds) {
  // From the goal at a landmark, the bound at a cell is that landmark's cost to it (every
  // other landmark's difference is no more, by the triangle inequality): BGL's optimal
  // cost on the graph the landmarks were built on (8-connected, no corner rule, the width
  // term in g), and at most the improved A*'s own graph's (with the corner rule).
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/demo.yaml"), PlanningMapParams{});
  const LandmarkHeuristic landmarks(map.traversable(), &map.penalty());
  test::BglGridAStar relaxed(map.traversable(), false, &map.penalty(), kDefaultWidthLambda);
  test::BglGridAStar cornered(map.traversable(), true, &map.penalty(), kDefaultWidthLambda);
  int checked = 0;
  for (const Cell l : landmarks.landmarks()) {
    const LandmarkHeuristic::Goal g = landmarks.goal(l);
    ASSERT_TRUE(g.known);
    for (const auto& [a, b] : random_pairs(map, test::samples(12), 100 + checked, 5.0)) {
      const double cost = relaxed.search(l, a);
      ASSERT_TRUE(std::isfinite(cost));
      EXPECT_NEAR(landmarks.bound(g, a.x, a.y), cost, 1e-5 * cost + 1e-6);
      EXPECT_LE(landmarks.bound(g, a.x, a.y), cornered.search(l, a) + 1e-9);
      // And between two cells neither of which is a landmark: under BGL's optimum.
      EXPECT_LE(landmarks.bound(landmarks.goal(b), a.x, a.y), cornered.search(a, b) + 1e-9);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4 * test::samples(12));
}

TEST(LandmarkHeuristic, IsNotTakenWhereItsBoundsWouldNotHold) {
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml"), PlanningMapParams{});
  const LandmarkHeuristic landmarks(map.traversable(), &map.penalty());
  AStar astar(map.traversable(), &map.penalty(), &map.headings());
  const auto pair = random_pairs(map, 1, 5, 60.0).front();
  // Costs below the landmarks' (no width term, a smaller lambda) or the paper's h: the
  // search is the one without them, cell for cell.
  SearchParams off = improved_search_params();
  off.width_term = WidthTerm::Off;
  SearchParams small = improved_search_params();
  small.lambda = 1.0;
  SearchParams in_h = improved_search_params();
  in_h.width_term = WidthTerm::InHeuristic;
  for (const SearchParams& params : {off, small, in_h}) {
    EXPECT_FALSE(landmarks.serves(params));
    const SearchResult a = astar.search(pair.first, pair.second, params);
    const SearchResult b = astar.search(pair.first, pair.second, params, nullptr, nullptr, &landmarks);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.counters.closed, b.counters.closed);
  }
  // A larger lambda costs more: the bounds hold.
  SearchParams large = improved_search_params();
  large.lambda = 3.0;
  EXPECT_TRUE(landmarks.serves(large));
  // Bounds built without a penalty are the geometric distance: they hold for any width term
  // in g.
  const LandmarkHeuristic plain(map.traversable(), {});
  EXPECT_TRUE(plain.serves(off));
  EXPECT_TRUE(plain.serves(small));
  EXPECT_FALSE(plain.serves(in_h));
  // Landmarks of another grid are refused, not misread.
  const PlanningMap other(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml"), PlanningMapParams{});
  AStar elsewhere(other.traversable(), &other.penalty(), &other.headings());
  EXPECT_THROW(elsewhere.search(pair.first, pair.second, improved_search_params(), nullptr, nullptr, &landmarks), EngineError);
  LandmarkParams bad;
  bad.landmarks = 9;
  EXPECT_THROW(LandmarkHeuristic(map.traversable(), &map.penalty(), bad), EngineError);
  bad.landmarks = 4;
  bad.lambda = -1;
  EXPECT_THROW(LandmarkHeuristic(map.traversable(), &map.penalty(), bad), EngineError);
}

TEST(LandmarkHeuristic, CellsOutsideTheLargestPartHaveNoBound) {
  // Two rooms, the larger on the left; a cell of the smaller knows nothing.
  OccupancyGrid grid(60, 20, 0.1, {0, 0}, CellState::Occupied);
  for (int y = 2; y < 18; ++y) {
    for (int x = 2; x < 40; ++x) grid.set({x, y}, CellState::Free);
    for (int x = 44; x < 58; ++x) grid.set({x, y}, CellState::Free);
  }
  const LandmarkHeuristic landmarks(grid, {}, LandmarkParams{2, 0.0});
  EXPECT_EQ(landmarks.cells(), 38 * 16);
  for (const Cell c : landmarks.landmarks()) EXPECT_LT(c.x, 40);
  EXPECT_FALSE(landmarks.goal({50, 10}).known);
  const LandmarkHeuristic::Goal g = landmarks.goal({30, 10});
  ASSERT_TRUE(g.known);
  EXPECT_EQ(landmarks.bound(g, 50, 10), 0.0);
  // Within the room, the landmarks are its far corners and the bound is the distance there.
  EXPECT_NEAR(landmarks.bound(g, 2, 10), 2.8, 1e-6);
}

}  // namespace
}  // namespace drift
