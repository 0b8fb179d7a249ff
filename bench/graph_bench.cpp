// The roadway graph of a map: our skeleton (Zhang-Suen over the pixels beside the last
// removals) as a ratio to OpenCV's cv::ximgproc::thinning, the same rule over the whole
// image each pass, in the same run; the whole graph (skeleton, pruning, nodes, edges); and
// a route corner to corner by the corridor (hierarchical) as a ratio to the full improved
// A* on the same pair, same run.
//
//   build/release/bench/drift_graph_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/ximgproc.hpp>

#include "bench/ratio_reporter.hpp"
#include "engine/grid/free_space_skeleton.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "engine/grid/roadway_graph.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/global/corridor_search.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/nav/random_pairs.hpp"

namespace drift {
namespace {

const OccupancyGrid& mine_b() {
  static const OccupancyGrid g = read_ros_map(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml");
  return g;
}

// A 600 m x 300 m working face (18 M cells), as the generator draws it.
const OccupancyGrid& large() {
  static const OccupancyGrid g = [] {
    RoadwayGeneratorParams p;
    p.extent_x_m = 600;
    p.extent_y_m = 300;
    p.seed = 5;
    return rasterize_layout(generate_roadway_layout(p), 0.1);
  }();
  return g;
}

void Ours(benchmark::State& state, const OccupancyGrid& (*map)()) {
  const OccupancyGrid& g = map();
  for (auto _ : state) benchmark::DoNotOptimize(free_space_skeleton(g));
  state.counters["cells"] = static_cast<double>(g.cell_count());
}

void OpenCv(benchmark::State& state, const OccupancyGrid& (*map)()) {
  const OccupancyGrid& g = map();
  cv::Mat in(g.height(), g.width(), CV_8UC1);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) in.at<std::uint8_t>(y, x) = g.is_free({x, y}) ? 255 : 0;
  }
  cv::Mat out;
  for (auto _ : state) cv::ximgproc::thinning(in, out, cv::ximgproc::THINNING_ZHANGSUEN);
}

void Graph(benchmark::State& state, const OccupancyGrid& (*map)()) {
  const OccupancyGrid& g = map();
  const DistanceField clearance(g);
  RoadwayGraph graph;
  for (auto _ : state) graph = extract_roadway_graph(g, clearance);
  state.counters["junctions"] = static_cast<double>(graph.count(RoadwayNodeKind::Junction));
  state.counters["dead_ends"] = static_cast<double>(graph.count(RoadwayNodeKind::DeadEnd));
  state.counters["edges"] = static_cast<double>(graph.edges.size());
}

// The planning map, its graph and the two free cells farthest apart along x of its largest
// region: a route corner to corner.
struct Routing {
  std::unique_ptr<PlanningMap> map;
  std::unique_ptr<RoadwayGraph> graph;  // on the heap: the corridor search refers to it
  std::unique_ptr<CorridorRouting> corridor;
  Cell start, goal;
};

const Routing& routing(const OccupancyGrid& (*grid)()) {
  static std::map<const OccupancyGrid& (*)(), Routing> cache;
  auto it = cache.find(grid);
  if (it != cache.end()) return it->second;
  Routing r;
  r.map = std::make_unique<PlanningMap>(grid(), PlanningMapParams{});
  r.graph = std::make_unique<RoadwayGraph>(extract_roadway_graph(r.map->grid(), r.map->clearance()));
  r.corridor = std::make_unique<CorridorRouting>(*r.map, *r.graph);
  const std::vector<Cell> region = largest_free_region(r.map->traversable(), &r.map->headings());
  r.start = *std::min_element(region.begin(), region.end(), [](Cell a, Cell b) { return a.x + a.y < b.x + b.y; });
  r.goal = *std::max_element(region.begin(), region.end(), [](Cell a, Cell b) { return a.x + a.y < b.x + b.y; });
  return cache.emplace(grid, std::move(r)).first->second;
}

void Hierarchical(benchmark::State& state, const OccupancyGrid& (*grid)()) {
  const Routing& r = routing(grid);
  AStar astar(r.map->traversable(), &r.map->penalty(), &r.map->headings());
  CorridorRoute route = r.corridor->search.search(astar, r.start, r.goal, improved_search_params());  // warm: pages touched once
  for (auto _ : state) route = r.corridor->search.search(astar, r.start, r.goal, improved_search_params());
  state.counters["length_m"] = route.search.length_m;
  state.counters["expanded"] = static_cast<double>(route.search.counters.closed);
  state.counters["corridor_cells"] = static_cast<double>(route.corridor_cells);
  state.counters["full"] = route.full_search;
}

void Flat(benchmark::State& state, const OccupancyGrid& (*grid)()) {
  const Routing& r = routing(grid);
  AStar astar(r.map->traversable(), &r.map->penalty(), &r.map->headings());
  SearchResult result = astar.search(r.start, r.goal, improved_search_params());  // warm, as above
  for (auto _ : state) result = astar.search(r.start, r.goal, improved_search_params());
  state.counters["length_m"] = result.length_m;
  state.counters["expanded"] = static_cast<double>(result.counters.closed);
}

}  // namespace
}  // namespace drift

int main(int argc, char** argv) {
  using drift::large, drift::mine_b;
  benchmark::RegisterBenchmark("skeleton/mine_b", drift::Ours, mine_b)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("opencv/mine_b", drift::OpenCv, mine_b)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("skeleton/600x300m", drift::Ours, large)->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("opencv/600x300m", drift::OpenCv, large)->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("graph/mine_b", drift::Graph, mine_b)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("graph/600x300m", drift::Graph, large)->Unit(benchmark::kMillisecond)->Iterations(2);
  benchmark::RegisterBenchmark("route_hierarchical/mine_b", drift::Hierarchical, mine_b)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("route_flat/mine_b", drift::Flat, mine_b)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("route_hierarchical/600x300m", drift::Hierarchical, large)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("route_flat/600x300m", drift::Flat, large)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  // Two ratio tables: ours against OpenCV, the corridor against the full search.
  drift::bench::RatioReporter reporter(std::vector<std::pair<std::string, std::string>>{
      {"skeleton/", "opencv/"}, {"route_hierarchical/", "route_flat/"}});
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
