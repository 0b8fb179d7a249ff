// The import on synthetic clouds with known truth that are not one level plane: a ramp,
// two levels crossing, a lattice finer than the grid, another up axis, stray returns far
// away, and an extent over a kilometre.
#include <gtest/gtest.h>

#include <optional>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/cloud/cloud_file.hpp"
#include "engine/cloud/cloud_import.hpp"
#include "engine/cloud/roadway_cloud.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "engine/nav/route_planner.hpp"
#include "tests/support/free_iou.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift {
namespace {

namespace fs = std::filesystem;

class CloudTerrain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_.emplace("terrain");
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string file(const std::string& name) { return dir_->file(name); }

  static RoadwayLayout layout(double x, double y, std::uint64_t seed) {
    RoadwayGeneratorParams g;
    g.extent_x_m = x;
    g.extent_y_m = y;
    g.seed = seed;
    return generate_roadway_layout(g);
  }
  // The 60 x 40 m layout's cloud (layout seed 3, cloud seed 5), tilted as the generator
  // tilts by default or not at all.
  static RoadwayCloud small_cloud(double density, bool tilted) {
    RoadwayCloudParams c;
    c.seed = 5;
    c.density = density;
    if (!tilted) c.tilt_x = c.tilt_y = 0.0;
    return generate_roadway_cloud(layout(60, 40, 3), c);
  }
  static std::string error_of(const std::string& path, const ImportParams& p) {
    try {
      import_cloud(path, p);
    } catch (const EngineError& e) {
      return e.what();
    }
    return "no error";
  }
  // The free cells of `truth` farthest apart along x that `map` lets the robot stand on,
  // with room round them, in the largest part of the map it can stand on (a pocket of floor walled in by the
  // clutter is not an end of the drift).
  static std::pair<Point2, Point2> far_ends(const OccupancyGrid& truth, const OccupancyGrid& got) {
    const PlanningMap map(got, {});
    const OccupancyGrid& t = map.traversable();
    std::vector<int> part(static_cast<std::size_t>(t.width()) * t.height(), -1);
    std::vector<long long> sizes;
    for (int y0 = 0; y0 < t.height(); ++y0) {
      for (int x0 = 0; x0 < t.width(); ++x0) {
        if (!t.is_free({x0, y0}) || part[static_cast<std::size_t>(y0) * t.width() + x0] >= 0) continue;
        const int id = static_cast<int>(sizes.size());
        sizes.push_back(0);
        std::vector<Cell> stack{{x0, y0}};
        part[static_cast<std::size_t>(y0) * t.width() + x0] = id;
        while (!stack.empty()) {
          const Cell c = stack.back();
          stack.pop_back();
          ++sizes.back();
          const Cell next[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
          for (const Cell& n : next) {
            if (!t.contains(n) || !t.is_free(n) || part[static_cast<std::size_t>(n.y) * t.width() + n.x] >= 0) continue;
            part[static_cast<std::size_t>(n.y) * t.width() + n.x] = id;
            stack.push_back(n);
          }
        }
      }
    }
    const int largest = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    Point2 lo{1e9, 0}, hi{-1e9, 0};
    for (int y = 0; y < truth.height(); ++y) {
      for (int x = 0; x < truth.width(); ++x) {
        const Point2 p = truth.centre_of({x, y});
        const std::optional<Cell> on = t.cell_at(p);
        if (!truth.is_free({x, y}) || !on) continue;
        const Cell c = *on;
        // With room round it: at a roadway's rounded tip the robot fits at one heading only.
        if (part[static_cast<std::size_t>(c.y) * t.width() + c.x] != largest || map.clearance().at(c) < 0.8) continue;
        if (p.x < lo.x) lo = p;
        if (p.x > hi.x) hi = p;
      }
    }
    return {lo, hi};
  }
  // Whether the robot's footprint can drive from a to b on the map.
  static bool joined(const OccupancyGrid& got, Point2 a, Point2 b) {
    const PlanningMap map(got, {});
    RoutePlanner planner(map);
    const Route r = planner.plan(a, b, RouteOptions{});
    std::printf("[ numbers  ] (%.1f, %.1f) to (%.1f, %.1f): %s, %.1f m\n", a.x, a.y, b.x, b.y,
                to_string(r.search.status), r.search.length_m);
    return r.search.status == SearchStatus::Found;
  }
  static inline std::optional<test::ScopedDir> dir_;
};

TEST_F(CloudTerrain, ARampOfTenDegreesOverAHundredMetresIsFollowed) {
  const RoadwayLayout l = layout(170, 40, 3);  // the ramp: x from 34 to 136 m, 18 m of rise
  RoadwayCloudParams c;
  c.seed = 5;
  c.density = 80;
  c.grade_deg = 10.0;
  c.tilt_x = c.tilt_y = 0.0;
  const RoadwayCloud cloud = generate_roadway_cloud(l, c);
  write_cloud(file("ramp.pcd"), cloud.points, CloudEncoding::PcdBinaryCompressed);
  // Levelling by the largest plane would take this ramp, a perfect plane holding most of
  // the floor, for a tilted scanner's floor; a ramp cloud from SLAM is level already.
  ImportParams p;
  p.level_floor = false;
  const ImportResult r = import_cloud(file("ramp.pcd"), p);
  EXPECT_GE(test::free_iou(cloud.scanned_truth, r.grid), 0.9);
  std::printf("[ numbers  ] grade p50 %.1f, p95 %.1f deg; %zu level(s)\n", r.report.grade_p50_deg, r.report.grade_p95_deg, r.report.levels.size());
  EXPECT_NEAR(r.report.grade_p95_deg, 10.0, 2.5);
  ASSERT_EQ(r.report.levels.size(), 1u);
  std::printf("[ numbers  ] floor heights %.2f to %.2f m\n", r.report.levels[0].z_min, r.report.levels[0].z_max);
  EXPECT_NEAR(r.report.levels[0].z_max - r.report.levels[0].z_min, 102 * std::tan(10 * M_PI / 180), 1.5);
  const auto [low_end, high_end] = far_ends(cloud.scanned_truth, r.grid);
  EXPECT_GT(high_end.x - low_end.x, 150.0);
  EXPECT_TRUE(joined(r.grid, low_end, high_end));
  // A ramp steeper than the robot may drive is not free.
  ImportParams gentle;
  gentle.level_floor = false;
  gentle.max_slope = 6.0;
  const ImportResult g = import_cloud(file("ramp.pcd"), gentle);
  EXPECT_GT(g.report.steep_patches, 1000);
  EXPECT_FALSE(joined(g.grid, low_end, high_end));
}

TEST_F(CloudTerrain, TwoLevelsCrossingAreToldApartAndNeverMerged) {
  const RoadwayLayout l = layout(60, 60, 7);  // as `drift generate --cloud --size 60x60 --seed 7 --levels 2`
  RoadwayCloudParams c;
  c.seed = 7;
  c.density = 80;
  c.levels = 2;
  const RoadwayCloud cloud = generate_roadway_cloud(l, c);
  write_cloud(file("levels.pcd"), cloud.points, CloudEncoding::PcdBinaryCompressed);
  const ImportResult any = import_cloud(file("levels.pcd"), {});
  ASSERT_EQ(any.report.levels.size(), 2u);
  EXPECT_FALSE(any.report.warnings.empty());
  for (int level = 0; level < 2; ++level) {
    ImportParams p;
    p.level = level;
    const ImportResult r = import_cloud(file("levels.pcd"), p);
    EXPECT_EQ(r.report.level, level);
    EXPECT_GE(test::free_iou(cloud.level_truths[level], r.grid), 0.9) << level;
    // Not merged: the other level's own roadways are not free here.
    const test::FreeOverlap other = test::free_overlap(cloud.level_truths[1 - level], r.grid);
    const test::FreeOverlap own = test::free_overlap(cloud.level_truths[level], r.grid);
    EXPECT_LT(other.both, own.both / 2 + 1) << level;
  }
  ImportParams third;
  third.level = 2;
  EXPECT_NE(error_of(file("levels.pcd"), third).find("the cloud has 2"), std::string::npos) << error_of(file("levels.pcd"), third);
}

TEST_F(CloudTerrain, ALatticeCloudKeepsItsWallsAtAFinerResolution) {
  // Points on a 0.1 m lattice: the floor at each free cell's centre, the roof over it, the
  // walls every 0.1 m up the rock faces.
  const RoadwayLayout l = layout(60, 40, 3);
  const OccupancyGrid truth = rasterize_layout(l, 0.1);
  std::vector<CloudPoint> pts;
  for (int y = 1; y + 1 < truth.height(); ++y) {
    for (int x = 1; x + 1 < truth.width(); ++x) {
      if (!truth.is_free({x, y})) continue;
      const Point2 c = truth.centre_of({x, y});
      pts.push_back({static_cast<float>(c.x), static_cast<float>(c.y), 0.0f, 1.0f});
      pts.push_back({static_cast<float>(c.x), static_cast<float>(c.y), 3.5f, 1.0f});
      const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        if (truth.is_free({x + dx[d], y + dy[d]})) continue;
        for (int k = 0; k <= 35; ++k) {
          pts.push_back({static_cast<float>(c.x + 0.05 * dx[d]), static_cast<float>(c.y + 0.05 * dy[d]), 0.1f * k, 1.0f});
        }
      }
    }
  }
  write_cloud(file("lattice.pcd"), pts, CloudEncoding::PcdBinary);
  for (double res : {0.1, 0.05}) {
    ImportParams p;
    p.resolution = res;
    const ImportResult r = import_cloud(file("lattice.pcd"), p);
    std::printf("[ numbers  ] at %.2f m: spacing %.3f m, evidence radius %d\n", res, r.report.point_spacing_m, r.report.evidence_radius_cells);
    EXPECT_GE(test::free_iou(truth, r.grid), 0.9) << res;
    // Walls kept: no truly occupied cell beside a free one is free in the import.
    int walls = 0, lost = 0;
    for (int y = 1; y + 1 < truth.height(); ++y) {
      for (int x = 1; x + 1 < truth.width(); ++x) {
        if (truth.is_free({x, y})) continue;
        if (!truth.is_free({x + 1, y}) && !truth.is_free({x - 1, y}) && !truth.is_free({x, y + 1}) && !truth.is_free({x, y - 1})) continue;
        ++walls;
        const Point2 c = truth.centre_of({x, y});
        lost += r.grid.is_free_at(c);
      }
    }
    std::printf("[ numbers  ] at %.2f m: %d of %d wall cells free\n", res, lost, walls);
    EXPECT_EQ(lost, 0) << res;
  }
  // Far finer than the points: refused, naming a resolution that works.
  ImportParams fine;
  fine.resolution = 0.02;
  const std::string e = error_of(file("lattice.pcd"), fine);
  EXPECT_NE(e.find("use a resolution of"), std::string::npos) << e;
}

TEST_F(CloudTerrain, AYUpCloudIsFoundOrGivenAndAWrongAxisRefused) {
  RoadwayCloud cloud = small_cloud(80, true);
  // Up becomes +y: (x, y, z) -> (x, z, -y).
  for (CloudPoint& q : cloud.points) q = {q.x, q.z, -q.y, q.intensity};
  write_cloud(file("yup.pcd"), cloud.points, CloudEncoding::PcdBinary);
  const ImportResult found = import_cloud(file("yup.pcd"), {});
  EXPECT_EQ(found.report.up_axis, "+y");
  EXPECT_TRUE(found.report.up_detected);
  EXPECT_GE(test::free_iou(cloud.scanned_truth, found.grid), 0.95);
  ImportParams given;
  given.up = "y";
  const ImportResult r = import_cloud(file("yup.pcd"), given);
  EXPECT_FALSE(r.report.up_detected);
  EXPECT_GE(test::free_iou(cloud.scanned_truth, r.grid), 0.95);
  ImportParams wrong;
  wrong.up = "z";
  const std::string e = error_of(file("yup.pcd"), wrong);
  std::printf("[ numbers  ] with z up: %s\n", e.c_str());
  EXPECT_NE(e.find("--up"), std::string::npos) << e;
}

TEST_F(CloudTerrain, StrayPointsAHundredMetresAwayAreDroppedAndCounted) {
  RoadwayCloud cloud = small_cloud(80, true);
  const std::size_t before = cloud.points.size();
  for (int i = 0; i < 600; ++i) {
    // A little cloud of returns 100 m beyond the scan, and single ones scattered further.
    const float s = 0.01f * static_cast<float>(i % 100);
    cloud.points.push_back({160.0f + s, 20.0f + 0.5f * s, 1.0f + s, 0.0f});
    if (i % 10 == 0) cloud.points.push_back({-100.0f - i, 300.0f + i, -50.0f, 0.0f});
  }
  write_cloud(file("strays.pcd"), cloud.points, CloudEncoding::PcdBinary);
  const ImportResult r = import_cloud(file("strays.pcd"), {});
  EXPECT_GE(r.report.stray_points + r.report.isolated_points, static_cast<std::int64_t>(cloud.points.size() - before));
  EXPECT_GE(r.report.stray_points, 600);
  EXPECT_LT(r.report.dense_box[3], 70.0);  // the dense part ends with the layout
  EXPECT_GE(test::free_iou(cloud.scanned_truth, r.grid), 0.95);
}

TEST_F(CloudTerrain, AnExtentOverAKilometreImports) {
  // Four scans of one layout, a kilometre apart and 200 m up: 1.06 km x 1.04 km x 204 m.
  const RoadwayCloud cloud = small_cloud(60, false);
  std::vector<CloudPoint> pts;
  const float shift[4][3] = {{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {1000, 1000, 200}};
  for (const auto& d : shift) {
    for (const CloudPoint& q : cloud.points) pts.push_back({q.x + d[0], q.y + d[1], q.z + d[2], q.intensity});
  }
  write_cloud(file("kilometre.pcd"), pts, CloudEncoding::PcdBinaryCompressed);
  ImportParams p;
  p.resolution = 0.2;  // 0.1 m voxels; a 0.1 m grid of it would pass the 64 M cell limit
  p.voxel = 0.1;
  const ImportResult r = import_cloud(file("kilometre.pcd"), p);
  EXPECT_GT(r.grid.width() * r.grid.resolution(), 1000.0);
  EXPECT_GT(r.grid.height() * r.grid.resolution(), 1000.0);
  EXPECT_EQ(r.report.stray_points, 0);
  // Each copy is the scan: the first one's free space as the truth says.
  const test::FreeOverlap first = test::free_overlap(cloud.scanned_truth, r.grid);
  EXPECT_GE(static_cast<double>(first.both) / static_cast<double>(first.both + first.truth_only), 0.9);
  const OccupancyGrid& t = cloud.scanned_truth;
  long long hit = 0, free_cells = 0;
  for (int y = 0; y < t.height(); ++y) {
    for (int x = 0; x < t.width(); ++x) {
      if (!t.is_free({x, y})) continue;
      ++free_cells;
      const Point2 q = t.centre_of({x, y});
      const Point2 far{q.x + 1000.0, q.y + 1000.0};
      hit += r.grid.is_free_at(far);
    }
  }
  EXPECT_GE(static_cast<double>(hit) / static_cast<double>(free_cells), 0.9);
}

}  // namespace
}  // namespace drift
