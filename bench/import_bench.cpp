// Point-cloud import against PCL's reading of the same file alone, in the same run: a
// generated 10 M-point binary PCD of the mine_a layout. Peak memory is measured on the
// command line (see the README): /usr/bin/time -v drift import CLOUD -o MAP.yaml.
//
//   build/release/bench/drift_import_bench [--keep /path/cloud.pcd]
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "bench/ratio_reporter.hpp"
#include "engine/cloud/cloud_file.hpp"
#include "engine/cloud/cloud_import.hpp"
#include "engine/cloud/roadway_cloud.hpp"
#include "engine/grid/roadway_generator.hpp"

namespace drift {
namespace {

std::string g_cloud;

void PclRead(benchmark::State& state) {
  long long n = 0;
  for (auto _ : state) n = read_cloud_with_pcl(g_cloud);
  state.counters["points"] = static_cast<double>(n);
}

void Import(benchmark::State& state) {
  ImportResult r;
  for (auto _ : state) r = import_cloud(g_cloud, {});
  for (const ImportStage& s : r.report.stages) state.counters[s.name + "_ms"] = s.ms;
}

}  // namespace
}  // namespace drift

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("drift_import_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  drift::g_cloud = (dir / "mine_a_10M.pcd").string();
  {
    drift::RoadwayGeneratorParams g;
    g.extent_x_m = 160;
    g.extent_y_m = 110;
    g.seed = 11;
    drift::RoadwayCloudParams c;
    c.density = 720;  // about 10 M points on this layout
    c.seed = 11;
    const auto cloud = drift::generate_roadway_cloud(drift::generate_roadway_layout(g), c);
    drift::write_cloud(drift::g_cloud, cloud.points, drift::CloudEncoding::PcdBinary);
    std::printf("generated %zu points in %s (%.0f MB)\n", cloud.points.size(), drift::g_cloud.c_str(),
                static_cast<double>(fs::file_size(drift::g_cloud)) / 1e6);
  }
  benchmark::RegisterBenchmark("pcl_read/mine_a_10M", drift::PclRead)->Unit(benchmark::kMillisecond)->Iterations(3);
  benchmark::RegisterBenchmark("import/mine_a_10M", drift::Import)->Unit(benchmark::kMillisecond)->Iterations(3);
  benchmark::Initialize(&argc, argv);
  drift::bench::RatioReporter reporter("import/", "pcl_read/");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  fs::remove_all(dir);
}
