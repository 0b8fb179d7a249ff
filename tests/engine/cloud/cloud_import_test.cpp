#include "engine/cloud/cloud_import.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

#include "engine/cloud/cloud_file.hpp"
#include "engine/cloud/roadway_cloud.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "engine/nav/random_pairs.hpp"
#include "tests/support/free_iou.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift {
namespace {

namespace fs = std::filesystem;

class CloudImport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_.emplace("cloud");
    RoadwayGeneratorParams g;
    g.extent_x_m = 60;
    g.extent_y_m = 40;
    g.seed = 3;
    layout_ = new RoadwayLayout(generate_roadway_layout(g));
    RoadwayCloudParams c;
    c.seed = 5;
    cloud_ = new RoadwayCloud(generate_roadway_cloud(*layout_, c));
    write_cloud(file("roadway.pcd"), cloud_->points, CloudEncoding::PcdBinaryCompressed);
  }
  static void TearDownTestSuite() {
    dir_.reset();
    delete cloud_;
    delete layout_;
  }
  static std::string file(const std::string& name) { return dir_->file(name); }

  static inline std::optional<test::ScopedDir> dir_;
  static inline RoadwayLayout* layout_ = nullptr;
  static inline RoadwayCloud* cloud_ = nullptr;
};

TEST_F(CloudImport, RecoversTheScannedFreeSpaceAndIsClosed) {
  const ImportResult r = import_cloud(file("roadway.pcd"), {});
  ASSERT_EQ(r.status, ImportStatus::Done);
  const double iou = test::free_iou(cloud_->scanned_truth, r.grid);
  std::printf("[ numbers  ] import IoU %.4f; %lld free cells; %.0f ms\n", iou, static_cast<long long>(r.report.free_cells),
              r.report.total_ms);
  EXPECT_GE(iou, 0.95);
  // Closed: no free cell on the border, so none is connected to it.
  for (int x = 0; x < r.grid.width(); ++x) {
    EXPECT_FALSE(r.grid.is_free({x, 0}));
    EXPECT_FALSE(r.grid.is_free({x, r.grid.height() - 1}));
  }
  for (int y = 0; y < r.grid.height(); ++y) {
    EXPECT_FALSE(r.grid.is_free({0, y}));
    EXPECT_FALSE(r.grid.is_free({r.grid.width() - 1, y}));
  }
  EXPECT_EQ(r.report.unknown_cells, 0);  // closed as obstacles
  ASSERT_EQ(r.report.stages.size(), 8u);
  EXPECT_EQ(r.report.up_axis, "+z");
  EXPECT_TRUE(r.report.up_detected);
  EXPECT_EQ(r.report.levels.size(), 1u);
  EXPECT_EQ(r.report.stray_points, 0);
  EXPECT_EQ(r.report.stages.front().name, "load");
}

TEST_F(CloudImport, FloorTiltIsRemovedUpToTenDegrees) {
  const double tilts[][2] = {{0, 0}, {5, 0}, {0, -8}, {7, 7}, {10, 0}};
  for (const auto& t : tilts) {
    RoadwayCloudParams c;
    c.seed = 9;
    c.density = 60;
    c.tilt_x = t[0];
    c.tilt_y = t[1];
    const RoadwayCloud cloud = generate_roadway_cloud(*layout_, c);
    write_cloud(file("tilted.pcd"), cloud.points, CloudEncoding::PcdBinary);
    const ImportResult r = import_cloud(file("tilted.pcd"), {});
    const double expected = std::acos(std::cos(t[0] * M_PI / 180) * std::cos(t[1] * M_PI / 180)) * 180 / M_PI;
    EXPECT_NEAR(r.report.floor_tilt_deg, expected, 0.5) << t[0] << "," << t[1];
    EXPECT_LE(r.report.levelled_tilt_deg, 0.5) << t[0] << "," << t[1];
  }
}

TEST_F(CloudImport, APlanOnTheImportedMapStaysOnTrulyFreeCells) {
  const ImportResult r = import_cloud(file("roadway.pcd"), {});
  const PlanningMap map(r.grid, {});
  RoutePlanner planner(map);
  // The two truly free cells farthest apart along x that the import also has free.
  const OccupancyGrid& truth = cloud_->scanned_truth;
  int routes = 0;
  for (const auto& [a, b] : random_pairs(map, 5, 8, 30.0)) {
    const Route route = planner.plan(a, b, RouteOptions{});
    ASSERT_EQ(route.search.status, SearchStatus::Found);
    ++routes;
    for (const Point2& p : route.path_m) {
      ASSERT_TRUE(truth.contains_point(p));
      EXPECT_TRUE(truth.is_free_at(p)) << p.x << "," << p.y;
    }
  }
  EXPECT_EQ(routes, 5);
}

TEST_F(CloudImport, EveryEncodingAndExtraFieldGivesTheSameGrid) {
  RoadwayCloudParams c;
  c.seed = 4;
  c.density = 60;
  const RoadwayCloud cloud = generate_roadway_cloud(*layout_, c);
  write_cloud(file("ref.pcd"), cloud.points, CloudEncoding::PcdBinaryCompressed, CloudExtraField::Intensity);
  const OccupancyGrid ref = import_cloud(file("ref.pcd"), {}).grid;
  struct Variant {
    const char* name;
    CloudEncoding encoding;
    CloudExtraField extra;
  };
  const Variant variants[] = {{"binary.pcd", CloudEncoding::PcdBinary, CloudExtraField::Intensity},
                              {"ascii.pcd", CloudEncoding::PcdAscii, CloudExtraField::Intensity},
                              {"plain.pcd", CloudEncoding::PcdBinary, CloudExtraField::None},
                              {"rgb.pcd", CloudEncoding::PcdBinaryCompressed, CloudExtraField::Rgb},
                              {"cloud.ply", CloudEncoding::Ply, CloudExtraField::Intensity}};
  for (const Variant& v : variants) {
    write_cloud(file(v.name), cloud.points, v.encoding, v.extra);
    const ImportResult r = import_cloud(file(v.name), {});
    ASSERT_EQ(r.grid.width(), ref.width()) << v.name;
    ASSERT_EQ(r.grid.height(), ref.height()) << v.name;
    std::int64_t differ = 0;
    ref.cells().for_each_difference(r.grid.cells(), [&](Cell) { ++differ; });
    EXPECT_EQ(differ, 0) << v.name;
  }
}

TEST_F(CloudImport, BadFilesGiveClearErrors) {
  auto code_of = [](const std::string& path, ImportParams p = {}) {
    try {
      import_cloud(path, p);
    } catch (const EngineError& e) {
      return std::string(to_string(e.code())) + ": " + e.what();
    }
    return std::string("no error");
  };
  std::ofstream(file("empty.pcd")).close();
  EXPECT_NE(code_of(file("empty.pcd")).find("invalid_format"), std::string::npos);
  std::ofstream(file("text.pcd")) << "this is not a point cloud\n";
  EXPECT_NE(code_of(file("text.pcd")).find("invalid_format"), std::string::npos);
  EXPECT_NE(code_of(file("missing.pcd")).find("not_found"), std::string::npos);
  // Found by fuzzing: header fields again after DATA, which PCL's reader goes on parsing
  // (it crashed copying past its buffers); refused before PCL sees the file.
  const std::string after_data = std::string(DRIFT_MAPS_DIR) + "/../fuzz/corpus/cloud_import/regression-header-after-data.pcd";
  EXPECT_NE(code_of(after_data).find("after the DATA line"), std::string::npos) << code_of(after_data);
  // And a PLY whose vertex count is -6, for which PCL allocated 32 GB.
  const std::string negative = std::string(DRIFT_MAPS_DIR) + "/../fuzz/corpus/cloud_import/regression-ply-negative-count.ply";
  EXPECT_NE(code_of(negative).find("element count"), std::string::npos) << code_of(negative);
  // And a header line of only a carriage return, on which PCL's reader dereferenced null.
  const std::string cr_line =
      std::string(DRIFT_MAPS_DIR) + "/../fuzz/corpus/cloud_import/regression-pcd-carriage-return-line.pcd";
  EXPECT_NE(code_of(cr_line).find("blank header line"), std::string::npos) << code_of(cr_line);
  // Truncated: the first half of a binary file.
  {
    std::ifstream in(file("roadway.pcd"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_cloud(file("whole.pcd"), cloud_->points, CloudEncoding::PcdBinary, CloudExtraField::None);
    std::ifstream whole(file("whole.pcd"), std::ios::binary);
    std::string w((std::istreambuf_iterator<char>(whole)), std::istreambuf_iterator<char>());
    std::ofstream(file("truncated.pcd"), std::ios::binary) << w.substr(0, w.size() / 2);
    EXPECT_NE(code_of(file("truncated.pcd")).find("invalid_format"), std::string::npos) << code_of(file("truncated.pcd"));
    // A header that claims far more points than the limit, consistently.
    std::string lie = w;
    auto replace_line = [&](std::string& text, const std::string& key, const std::string& line) {
      const auto at = text.find(key + " ");
      text.replace(at, text.find('\n', at) - at, line);
    };
    replace_line(lie, "POINTS", "POINTS 99999999999");
    replace_line(lie, "WIDTH", "WIDTH 99999999999");
    std::ofstream(file("lie.pcd"), std::ios::binary) << lie;
    EXPECT_NE(code_of(file("lie.pcd")).find("too_large"), std::string::npos) << code_of(file("lie.pcd"));
    // A header whose counts disagree, or with a mangled key: refused before PCL reads it.
    std::string mixed = w;
    replace_line(mixed, "POINTS", "POINTS 12");
    std::ofstream(file("mixed.pcd"), std::ios::binary) << mixed;
    EXPECT_NE(code_of(file("mixed.pcd")).find("WIDTH x HEIGHT"), std::string::npos) << code_of(file("mixed.pcd"));
    std::string mangled = w;
    replace_line(mangled, "WIDTH", "TH 529459");
    std::ofstream(file("mangled.pcd"), std::ios::binary) << mangled;
    EXPECT_NE(code_of(file("mangled.pcd")).find("unknown header field"), std::string::npos) << code_of(file("mangled.pcd"));
  }
  // All NaN.
  std::vector<CloudPoint> nan_points(500, CloudPoint{NAN, NAN, NAN, 0});
  write_cloud(file("nan.pcd"), nan_points, CloudEncoding::PcdBinary, CloudExtraField::None);
  EXPECT_NE(code_of(file("nan.pcd")).find("no finite points"), std::string::npos) << code_of(file("nan.pcd"));
  // No ground: points strewn through a 10 m cube, no surface among them.
  {
    std::vector<CloudPoint> strewn;
    std::uint64_t s = 12345;
    auto next = [&] { return static_cast<float>(((s = s * 6364136223846793005ull + 1442695040888963407ull) >> 40) % 100000) * 1e-4f; };
    for (int i = 0; i < 300000; ++i) strewn.push_back({10 * next(), 10 * next(), 10 * next(), 0});
    write_cloud(file("strewn.pcd"), strewn, CloudEncoding::PcdBinary, CloudExtraField::None);
    EXPECT_NE(code_of(file("strewn.pcd")).find("no floor"), std::string::npos) << code_of(file("strewn.pcd"));
  }
  // All one plane: a wall 10 m long, 3 m high, nothing else (whichever way is up).
  std::vector<CloudPoint> wall;
  for (int i = 0; i < 4000; ++i) wall.push_back({0.1f * (i % 100), 0.0f, 0.075f * (i / 100), 0});
  write_cloud(file("wall.pcd"), wall, CloudEncoding::PcdBinary, CloudExtraField::None);
  EXPECT_NE(code_of(file("wall.pcd")).find("one plane"), std::string::npos) << code_of(file("wall.pcd"));
  // Every point equal.
  std::vector<CloudPoint> same(1000, CloudPoint{3.0f, 4.0f, 5.0f, 0});
  write_cloud(file("same.pcd"), same, CloudEncoding::PcdBinary, CloudExtraField::None);
  EXPECT_NE(code_of(file("same.pcd")).find("one 0.1 m voxel"), std::string::npos) << code_of(file("same.pcd"));
  // Points at 1e30.
  std::vector<CloudPoint> huge;
  for (int i = 0; i < 1000; ++i) huge.push_back({1e30f * (1 + i % 7), 1e30f, 1e30f * (i % 3), 0});
  write_cloud(file("huge.pcd"), huge, CloudEncoding::PcdBinary, CloudExtraField::None);
  EXPECT_NE(code_of(file("huge.pcd")).find("beyond 1e7 m"), std::string::npos) << code_of(file("huge.pcd"));
  // A grid over the cell limit.
  ImportParams small;
  small.max_cells = 1000;
  EXPECT_NE(code_of(file("roadway.pcd"), small).find("too_large"), std::string::npos);
  ImportParams bad;
  bad.resolution = 0.0;
  EXPECT_NE(code_of(file("roadway.pcd"), bad).find("resolution"), std::string::npos);
}

class Cancelling : public ImportObserver {
 public:
  Cancelling(CancelToken& t, std::string at, int calls = 1) : token_(t), at_(std::move(at)), calls_(calls) {}
  void on_progress(const std::string& stage, double fraction) override {
    last_fraction = fraction;
    stages.push_back(stage);
    if (stage == at_ && --calls_ == 0) token_.cancel();
  }
  double last_fraction = 0;
  std::vector<std::string> stages;

 private:
  CancelToken& token_;
  std::string at_;
  int calls_;
};

TEST_F(CloudImport, ProgressIsReportedAndCancelStopsIt) {
  CancelToken token;
  Cancelling obs(token, "downsample");
  const ImportResult r = import_cloud(file("roadway.pcd"), {}, &obs, &token);
  EXPECT_EQ(r.status, ImportStatus::Cancelled);
  EXPECT_EQ(obs.stages.back(), "downsample");
  EXPECT_LT(obs.last_fraction, 1.0);
}

// The raster reports its windows as it goes and stops between them when cancelled.
TEST_F(CloudImport, TheRasterReportsEachWindowAndCancelStopsItBetweenThem) {
  ImportParams p;
  p.max_passer_m2 = 1.0;  // the rules reach 177 cells at 0.1 m
  p.raster_window = 400;  // cores of 118 cells (two thirds of the reach): 20 windows
  CancelToken never;
  Cancelling all(never, "none");
  ASSERT_EQ(import_cloud(file("roadway.pcd"), p, &all, &never).status, ImportStatus::Done);
  const auto first = std::find(all.stages.begin(), all.stages.end(), "raster");
  EXPECT_GE(std::count(first, all.stages.end(), "raster"), 10) << "a report a window, then the stage's end";
  CancelToken token;
  Cancelling obs(token, "raster", 2);
  const ImportResult r = import_cloud(file("roadway.pcd"), p, &obs, &token);
  EXPECT_EQ(r.status, ImportStatus::Cancelled);
  EXPECT_EQ(obs.stages.back(), "raster");
  EXPECT_GT(obs.last_fraction, 0.85);
  EXPECT_LT(obs.last_fraction, 1.0);
}

// Where the rules reach far (fine cells, the largest passer-by), a core keeps two thirds of
// the reach whatever the window asked: at 0.05 m the reach passes the grid, one window.
TEST_F(CloudImport, AReachPastTheWindowWidensItAndNeverCutsItIntoSlivers) {
  ImportParams p;
  p.resolution = 0.05;
  p.max_passer_m2 = 20.0;
  p.raster_window = 64;
  const ImportResult r = import_cloud(file("roadway.pcd"), p);
  ASSERT_EQ(r.status, ImportStatus::Done);
  EXPECT_EQ(r.report.raster_windows, 1);
  EXPECT_GT(r.report.free_cells, 100000);
}

}  // namespace
}  // namespace drift
