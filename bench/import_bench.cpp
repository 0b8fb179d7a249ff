// Point-cloud import against PCL's reading of the same file alone, in the same run: a
// generated 10 M-point binary PCD of the mine_a layout, and a cloud over a kilometre: four
// scans of a 60 x 40 m layout a kilometre apart and 200 m up (1.06 x 1.04 km x 204 m, at
// 0.1 m voxels into a 0.2 m grid). Peak memory is measured on the command line (see the
// README): /usr/bin/time -v drift import CLOUD -o MAP.yaml.
//
//   build/release/bench/drift_import_bench        (DRIFT_KEEP_CLOUDS=1 keeps the two clouds for /usr/bin/time)
//   DRIFT_BENCH_CLOUD=FILE drift_import_bench     (that cloud alone, once: bench/import_100m.sh)
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bench/pcl_reader.hpp"
#include "bench/ratio_reporter.hpp"
#include "engine/cloud/cloud_file.hpp"
#include "engine/cloud/cloud_import.hpp"
#include "engine/cloud/roadway_cloud.hpp"
#include "engine/grid/roadway_generator.hpp"

namespace drift {
namespace {

std::string g_cloud, g_kilometre;

void PclRead(benchmark::State& state, const std::string* path) {
  long long n = 0;
  for (auto _ : state) n = read_cloud_with_pcl(*path);
  state.counters["points"] = static_cast<double>(n);
}

void Import(benchmark::State& state, const std::string* path, double resolution) {
  ImportResult r;
  ImportParams p;
  p.resolution = resolution;
  p.voxel = 0.1;
  for (auto _ : state) r = import_cloud(*path, p);
  for (const ImportStage& s : r.report.stages) state.counters[s.name + "_ms"] = s.ms;
  state.counters["cells"] = static_cast<double>(r.grid.cell_count());
}

// A cloud's import and PCL's reading of it, `iterations` times each, as a ratio.
void register_pair(const char* name, const std::string* path, double resolution, int iterations) {
  benchmark::RegisterBenchmark((std::string("pcl_read/") + name).c_str(), PclRead, path)->Unit(benchmark::kMillisecond)->Iterations(iterations);
  benchmark::RegisterBenchmark((std::string("import/") + name).c_str(), Import, path, resolution)->Unit(benchmark::kMillisecond)->Iterations(iterations);
}

void run_all(int& argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  bench::RatioReporter reporter("import/", "pcl_read/");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}

}  // namespace
}  // namespace drift

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (const char* given = std::getenv("DRIFT_BENCH_CLOUD")) {
    drift::g_cloud = given;
    drift::register_pair("given", &drift::g_cloud, 0.1, 1);
    drift::run_all(argc, argv);
    return 0;
  }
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
  drift::g_kilometre = (dir / "kilometre.pcd").string();
  {
    drift::RoadwayGeneratorParams g;
    g.extent_x_m = 60;
    g.extent_y_m = 40;
    g.seed = 3;
    drift::RoadwayCloudParams c;
    c.seed = 5;
    c.tilt_x = c.tilt_y = 0.0;
    const auto one = drift::generate_roadway_cloud(drift::generate_roadway_layout(g), c);
    std::vector<drift::CloudPoint> pts;
    const float shift[4][3] = {{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {1000, 1000, 200}};
    for (const auto& d : shift) {
      for (const auto& q : one.points) pts.push_back({q.x + d[0], q.y + d[1], q.z + d[2], q.intensity});
    }
    drift::write_cloud(drift::g_kilometre, pts, drift::CloudEncoding::PcdBinary);
    std::printf("generated %zu points in %s, 1.06 x 1.04 km x 204 m\n", pts.size(), drift::g_kilometre.c_str());
  }
  drift::register_pair("mine_a_10M", &drift::g_cloud, 0.1, 3);
  drift::register_pair("kilometre", &drift::g_kilometre, 0.2, 3);
  drift::run_all(argc, argv);
  if (std::getenv("DRIFT_KEEP_CLOUDS")) std::printf("clouds kept in %s\n", dir.c_str());
  else fs::remove_all(dir);
}
