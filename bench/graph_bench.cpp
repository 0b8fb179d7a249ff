// The roadway graph of a map: our skeleton (Zhang-Suen over the pixels beside the last
// removals) as a ratio to OpenCV's cv::ximgproc::thinning, the same rule over the whole
// image each pass, in the same run; and the whole graph (skeleton, pruning, nodes, edges).
//
//   build/release/bench/drift_graph_bench
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/ximgproc.hpp>

#include "bench/ratio_reporter.hpp"
#include "engine/grid/free_space_skeleton.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "engine/grid/roadway_graph.hpp"
#include "engine/grid/ros_map_io.hpp"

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
  benchmark::Initialize(&argc, argv);
  drift::bench::RatioReporter reporter("skeleton/", "opencv/");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
