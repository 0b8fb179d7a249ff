// Hierarchical routing against the full improved A*: over seeded pairs on the bundled maps,
// generated working faces and generated mine levels, the corridor's route costs what the full search's does
// (within 1 % on average and at the 95th percentile); it keeps to the clearance rule, as
// every A* route does (its cells are the traversable ones); it widens, then falls back.
#include "engine/global/corridor_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <string>

#include "engine/core/engine_error.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/mine_level_generator.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/nav/random_pairs.hpp"
#include "tests/support/sanitizer_build.hpp"

namespace drift {
namespace {

struct Agreement {
  std::vector<double> excess;  // hierarchical cost / full cost - 1
  int full_searches = 0, widened = 0;
};

void compare(const PlanningMap& map, int pairs, std::uint64_t seed, Agreement& out, const std::string& what) {
  const RoadwayGraph graph = extract_roadway_graph(map.grid(), map.clearance());
  const CorridorRouting routing(map, graph);  // with its landmarks, as drift serve and drift plan route
  const CorridorSearch& corridor = routing.search;
  AStar astar(map.traversable(), &map.penalty(), &map.headings());
  const SearchParams params = improved_search_params();
  for (const auto& [start, goal] : random_pairs(map, pairs, seed, 20.0)) {
    const SearchResult full = astar.search(start, goal, params);
    ASSERT_EQ(full.status, SearchStatus::Found) << what;
    const CorridorRoute h = corridor.search(astar, start, goal, params);
    ASSERT_EQ(h.search.status, SearchStatus::Found) << what;
    out.excess.push_back(h.search.cost / full.cost - 1.0);
    EXPECT_GE(h.search.cost, full.cost - 1e-9) << what << ": the full search is optimal";
    out.full_searches += h.full_search;
    out.widened += h.widenings > 0;
    // Every cell of the route is one the robot's centre may take, as the full search's.
    for (const Cell c : h.search.path) ASSERT_TRUE(map.traversable().is_free(c)) << what;
    EXPECT_EQ(h.search.path.front(), start);
    EXPECT_EQ(h.search.path.back(), goal);
    if (!h.full_search) {
      ASSERT_FALSE(h.roadways.empty());
      double named = 0;
      for (const RoadwayLeg& l : h.roadways) {
        ASSERT_GE(l.edge, 0);
        ASSERT_LT(static_cast<std::size_t>(l.edge), graph.edges.size());
        named += l.length_m;
      }
      // The roadways it names run about as far as the route does.
      EXPECT_NEAR(named, h.search.length_m, 0.25 * h.search.length_m + 8.0) << what;
    }
  }
}

TEST(CorridorSearch, CostsWhatTheFullSearchCostsOnTheBundledMapsAndGeneratedLevels) {
  Agreement a;
  for (const char* id : {"demo", "mine_a", "mine_b"}) {
    const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + id + ".yaml"), PlanningMapParams{});
    compare(map, test::samples(40), 7, a, id);
  }
  for (std::uint64_t seed = 40; seed < 44; ++seed) {
    RoadwayGeneratorParams p;
    p.extent_x_m = 240;
    p.extent_y_m = 140;
    p.seed = seed;
    const PlanningMap map(rasterize_layout(generate_roadway_layout(p), 0.1), PlanningMapParams{});
    compare(map, test::samples(20), seed, a, "face " + std::to_string(seed));
  }
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    MineLevelParams p;
    p.extent_x_m = 400;
    p.extent_y_m = 200;
    p.seed = seed;
    const PlanningMap map(rasterize_layout(generate_mine_level(p), 0.1), PlanningMapParams{});
    compare(map, test::samples(20), seed, a, "mine level " + std::to_string(seed));
  }
  ASSERT_GE(a.excess.size(), static_cast<std::size_t>(test::samples(240)));  // 240 in release
  std::vector<double> e = a.excess;
  std::sort(e.begin(), e.end());
  double mean = 0;
  for (const double x : e) mean += x;
  mean /= static_cast<double>(e.size());
  const double p50 = e[e.size() / 2], p95 = e[e.size() * 95 / 100], worst = e.back();
  const auto exact = std::count_if(e.begin(), e.end(), [](double x) { return x < 1e-9; });
  std::cout << e.size() << " pairs: cost over the full search's mean " << 100 * mean << " %, p50 " << 100 * p50 << " %, p95 "
            << 100 * p95 << " %, worst " << 100 * worst << " %; " << exact << " the same cost; " << a.widened
            << " widened, " << a.full_searches << " fell back to the full search\n";
  EXPECT_LE(mean, 0.01);
  EXPECT_LE(p95, 0.01);
}

TEST(CorridorSearch, AStartOffTheGraphOrABlockedCorridorFallsBack) {
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/demo.yaml"), PlanningMapParams{});
  const RoadwayGraph graph = extract_roadway_graph(map.grid(), map.clearance());
  const CorridorSearch corridor(map.grid(), map.clearance(), graph);
  AStar astar(map.traversable(), &map.penalty(), &map.headings());
  const Cell start = *map.grid().cell_at({4, 11.5}), goal = *map.grid().cell_at({76, 31.5});
  const CorridorRoute ok = corridor.search(astar, start, goal, improved_search_params());
  ASSERT_EQ(ok.search.status, SearchStatus::Found);
  EXPECT_FALSE(ok.full_search);
  EXPECT_LT(ok.corridor_cells, static_cast<std::size_t>(map.grid().count(CellState::Free)));
  // A start in rock is the full search's to name.
  const CorridorRoute rock = corridor.search(astar, {0, 0}, goal, improved_search_params());
  EXPECT_EQ(rock.search.status, SearchStatus::StartBlocked);
  EXPECT_TRUE(rock.full_search);
  CorridorParams bad;
  bad.margin_m = -1;
  EXPECT_THROW(corridor.search(astar, start, goal, improved_search_params(), bad), EngineError);
  // A region keeps the search in: every cell, the full search's route; the cells of that
  // route but one, none (the start and goal inside, the way between them cut).
  const SearchResult whole = astar.search(start, goal, improved_search_params());
  const std::uint32_t in = 7u << SearchRegion::kMarkShift, out = 6u << SearchRegion::kMarkShift;
  std::vector<std::uint32_t> stamps(static_cast<std::size_t>(map.grid().cell_count()), in | 42u);
  const SearchResult everywhere = astar.search_within(SearchRegion{stamps, 7, 0, map.grid().width()}, start, goal, improved_search_params());
  EXPECT_EQ(everywhere.path, whole.path);
  std::fill(stamps.begin(), stamps.end(), 0);
  for (const Cell c : whole.path) stamps[static_cast<std::size_t>(map.grid().index(c))] = in;
  EXPECT_EQ(astar.search_within(SearchRegion{stamps, 7, 0, map.grid().width()}, start, goal, improved_search_params()).path, whole.path);
  stamps[static_cast<std::size_t>(map.grid().index(whole.path[whole.path.size() / 2]))] = out | 7u;
  EXPECT_EQ(astar.search_within(SearchRegion{stamps, 7, 0, map.grid().width()}, start, goal, improved_search_params()).status, SearchStatus::NoPath);
  // Stamps that are not one a cell are refused.
  const std::vector<std::uint32_t> few(10, in);
  EXPECT_THROW(astar.search_within(SearchRegion{few, 7, 0, map.grid().width()}, start, goal, improved_search_params()), EngineError);
}

TEST(CorridorSearch, ARoadwayBlockedSinceTheGraphWasMadeIsGoneRound) {
  const OccupancyGrid demo = read_ros_map(std::string(DRIFT_MAPS_DIR) + "/demo.yaml");
  const RoadwayGraph graph = extract_roadway_graph(demo, DistanceField(demo));
  const Point2 from{4, 11.5}, to{76, 31.5};
  // Wall off the roadway the route takes, half way along it.
  Cell middle;
  {
    const PlanningMap before(demo, PlanningMapParams{});
    AStar astar(before.traversable(), &before.penalty(), &before.headings());
    const SearchResult r = astar.search(*demo.cell_at(from), *demo.cell_at(to), improved_search_params());
    ASSERT_EQ(r.status, SearchStatus::Found);
    middle = r.path[r.path.size() / 2];
  }
  OccupancyGrid blocked = demo;
  for (int dy = -60; dy <= 60; ++dy) {
    for (int dx = -60; dx <= 60; ++dx) {
      const Cell c{middle.x + dx, middle.y + dy};
      if (blocked.contains(c) && dx * dx + dy * dy <= 3600) blocked.set(c, CellState::Occupied);
    }
  }
  const PlanningMap map(blocked, PlanningMapParams{});
  const CorridorSearch corridor(map.grid(), map.clearance(), graph, &map.penalty());
  AStar astar(map.traversable(), &map.penalty(), &map.headings());
  const SearchResult full = astar.search(*demo.cell_at(from), *demo.cell_at(to), improved_search_params());
  ASSERT_EQ(full.status, SearchStatus::Found);
  const CorridorRoute h = corridor.search(astar, *demo.cell_at(from), *demo.cell_at(to), improved_search_params());
  ASSERT_EQ(h.search.status, SearchStatus::Found);
  // The corridor's other way round (or a wider corridor, or the full search) finds it.
  EXPECT_NEAR(h.search.cost, full.cost, 0.01 * full.cost);
  for (const Cell c : h.search.path) ASSERT_TRUE(map.traversable().is_free(c));  // round the wall, not through it
}

}  // namespace
}  // namespace drift
