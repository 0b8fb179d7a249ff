// A* speed, reported against Boost Graph Library's astar_search on the same grids and
// queries in the same run (the ratio table at the end), plus one full-length plan with the
// width term on the largest bundled map.
//
//   build/release/bench/drift_astar_bench
#include <benchmark/benchmark.h>

#include <cstdio>

#include "bench/ratio_reporter.hpp"
#include "engine/global/astar.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/grid/movingai_io.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "tests/support/bgl_grid_astar.hpp"

namespace drift {
namespace {

const std::string kMovingAi = std::string(DRIFT_SHARED_DATA_DIR) + "/movingai/";

struct Benchmark {
  OccupancyGrid grid;
  std::vector<MovingAiScenario> scenarios;
};

const Benchmark& load(const std::string& map) {
  static std::map<std::string, Benchmark> cache;
  auto it = cache.find(map);
  if (it == cache.end()) {
    it = cache.emplace(map, Benchmark{read_movingai_map(kMovingAi + map),
                                      read_movingai_scenarios(kMovingAi + map + ".scen")}).first;
  }
  return it->second;
}

// One iteration = every scenario of the file; the counter gives microseconds per query.
void Ours(benchmark::State& state, const std::string& map) {
  const Benchmark& b = load(map);
  AStar astar(b.grid);
  SearchParams p;  // octile, corner rule
  double length = 0;
  for (auto _ : state) {
    for (const auto& s : b.scenarios) length += astar.search(s.start, s.goal, p).length_m;
  }
  benchmark::DoNotOptimize(length);
  // A rate inverted is time per unit: with the query count in millions, microseconds per query.
  state.counters["us_per_query"] =
      benchmark::Counter(static_cast<double>(state.iterations() * b.scenarios.size()) / 1e6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void Bgl(benchmark::State& state, const std::string& map) {
  const Benchmark& b = load(map);
  test::BglGridAStar bgl(b.grid, true);
  double cost = 0;
  for (auto _ : state) {
    for (const auto& s : b.scenarios) cost += bgl.search(s.start, s.goal);
  }
  benchmark::DoNotOptimize(cost);
}

// The longest plan across mine_b with the width term: time, expansions and state size.
void FullLengthWidthPlan(benchmark::State& state) {
  const PlanningMap map(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml"), {});
  AStar astar(map.traversable(), &map.penalty());
  // The first and last free cells of the traversable grid along x: the map's two far ends.
  Cell s{-1, -1}, g{-1, -1};
  const OccupancyGrid& t = map.traversable();
  for (int x = 0; x < t.width() && s.x < 0; ++x)
    for (int y = 0; y < t.height() && s.x < 0; ++y)
      if (t.is_free({x, y})) s = {x, y};
  for (int x = t.width() - 1; x >= 0 && g.x < 0; --x)
    for (int y = t.height() - 1; y >= 0 && g.x < 0; --y)
      if (t.is_free({x, y})) g = {x, y};
  SearchResult r;
  for (auto _ : state) r = astar.search(s, g, improved_search_params());
  state.counters["closed"] = static_cast<double>(r.counters.closed);
  state.counters["opened"] = static_cast<double>(r.counters.opened);
  state.counters["length_m"] = r.length_m;
  state.counters["state_bytes_per_cell"] =
      static_cast<double>(astar.state_bytes()) / static_cast<double>(t.cell_count());
}

}  // namespace
}  // namespace drift

int main(int argc, char** argv) {
  for (const char* map : {"Berlin_0_256.map", "random512-10-0.map"}) {
    benchmark::RegisterBenchmark((std::string("ours/") + map).c_str(), drift::Ours, std::string(map))
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("bgl/") + map).c_str(), drift::Bgl, std::string(map))
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("ours/full_length_width_plan/mine_b", drift::FullLengthWidthPlan)
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  drift::bench::RatioReporter reporter("ours/", "bgl/");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
