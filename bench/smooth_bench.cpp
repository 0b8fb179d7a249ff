// Adaptive smoothing of a long path (over 2,000 points, with the deviation and collision
// checks), reported as a ratio to the A* search that produced the path, in the same run.
//
//   build/release/bench/drift_smooth_bench
#include <benchmark/benchmark.h>

#include <memory>

#include "bench/ratio_reporter.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/grid/ros_map_io.hpp"

namespace drift {
namespace {

struct LongRoute {
  std::unique_ptr<PlanningMap> map;
  Cell start, goal;
  std::vector<Point2> raw;
};

const LongRoute& long_route() {
  static const LongRoute r = [] {
    auto map = std::make_unique<PlanningMap>(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml"), PlanningMapParams{});
    // Across the map from its far left to its far right (see maps/README.md).
    const Cell start = *map->grid().cell_at({4.05, 12.55});
    const Cell goal = *map->grid().cell_at({195.95, 82.05});
    RoutePlanner planner(*map);
    const Route route = planner.plan(start, goal, improved_search_params());
    return LongRoute{std::move(map), start, goal, route.path_m};
  }();
  return r;
}

void Search(benchmark::State& state) {
  const LongRoute& r = long_route();
  AStar astar(r.map->traversable(), &r.map->penalty(), &r.map->headings());
  for (auto _ : state) benchmark::DoNotOptimize(astar.search(r.start, r.goal, improved_search_params()));
  state.counters["points"] = static_cast<double>(r.raw.size());
}

void Smooth(benchmark::State& state) {
  const LongRoute& r = long_route();
  const AdaptiveSmoother smoother(r.map->checker(), r.map->clearance(), r.map->params().margin);
  SmoothedPath out;
  for (auto _ : state) out = smoother.smooth(r.raw, {});
  state.counters["points"] = static_cast<double>(r.raw.size());
  state.counters["fits"] = out.report.fits;
  state.counters["degree"] = out.report.degree;
}

}  // namespace
}  // namespace drift

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("smooth/mine_b_long_route", drift::Smooth)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("search/mine_b_long_route", drift::Search)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  drift::bench::RatioReporter reporter("smooth/", "search/");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
