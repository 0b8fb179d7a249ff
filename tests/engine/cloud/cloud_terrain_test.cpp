// The import on synthetic clouds with known truth that are not one level plane: a ramp,
// two levels crossing, a lattice finer than the grid, another up axis, people seen as the
// scanner went by, stray returns far away, and an extent over a kilometre.
#include <gtest/gtest.h>

#include <optional>
#include <random>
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
#include "tests/support/sanitizer_build.hpp"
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

// A ledge across every drift, the floor beyond it higher: a step the chassis may take
// (under --max-step) is driven over; one twice that is an obstacle, wall to wall.
TEST_F(CloudTerrain, ALedgeOverTheStepLimitIsAnObstacleAndOneUnderItIsNot) {
  RoadwayCloudParams c;
  c.seed = 5;
  c.density = 80;
  c.tilt_x = c.tilt_y = 0.0;
  const RoadwayCloud flat = generate_roadway_cloud(layout(100, 40, 3), c);
  ImportParams p;
  p.level_floor = false;
  std::pair<Point2, Point2> ends;
  // Under the sanitizers the two that decide: under the limit, and twice it.
  const std::vector<double> rises = test::kUnderSanitizer ? std::vector<double>{0.1, 0.4} : std::vector<double>{0.1, 0.25, 0.4, 0.6};
  for (const double rise : rises) {
    std::vector<CloudPoint> points = flat.points;
    for (CloudPoint& q : points) {
      if (q.x > 50.0f) q.z += static_cast<float>(rise);
    }
    const std::string name = file("ledge.pcd");
    write_cloud(name, points, CloudEncoding::PcdBinary);
    const ImportResult r = import_cloud(name, p);
    if (rise == 0.1) ends = far_ends(flat.scanned_truth, r.grid);
    std::printf("[ numbers  ] a ledge of %.2f m: ", rise);
    const bool across = joined(r.grid, ends.first, ends.second);
    if (rise <= 0.1) {
      EXPECT_TRUE(across) << rise;
    } else if (rise >= 0.4) {
      EXPECT_FALSE(across) << rise;
    }
  }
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

// People seen as a handheld scanner went by (the floor seen under them at other moments,
// a person's height and no higher, no wider than a person) are not obstacles; a cabinet or a
// pallet hiding its floor, a prop reaching the roof, a rail on legs, a belt conveyor's tail
// end and a stack wider than a person stay.
TEST_F(CloudTerrain, PeopleSeenAsTheScannerWentByGoAndWhatHidesItsFloorOrReachesHigherStays) {
  RoadwayCloud cloud = small_cloud(80, false);
  const PlanningMap truth(cloud.scanned_truth, {});
  // Places in the open, 6 m apart, by the truth's clearance.
  std::vector<Point2> open;
  for (int y = 0; y < truth.grid().height(); y += 5) {
    for (int x = 0; x < truth.grid().width(); x += 5) {
      const Point2 p = truth.grid().centre_of({x, y});
      if (truth.clearance().at({x, y}) < 2.0) continue;
      if (std::all_of(open.begin(), open.end(), [&](Point2 q) { return std::hypot(p.x - q.x, p.y - q.y) > 6.0; })) open.push_back(p);
    }
  }
  ASSERT_GE(open.size(), 11u);
  auto add = [&](float x, float y, float z) { cloud.points.push_back({x, y, z, 0.0f}); };
  // A person walking past a handheld scanner: returns from 0.3 m to 1.75 m up within 0.25 m
  // of them, seen at each of five steps 0.3 m apart (a trail, as the real scans hold them).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto person = [&](Point2 at) {
    for (int step = 0; step < 5; ++step) {
      for (int k = 0; k < 400; ++k) {
        const double a = 2.0 * M_PI * unit(rng), d = 0.25 * std::sqrt(unit(rng)), z = 0.3 + 1.45 * unit(rng);
        add(static_cast<float>(at.x - 0.6 + 0.3 * step + d * std::cos(a)), static_cast<float>(at.y + d * std::sin(a)), static_cast<float>(z));
      }
    }
  };
  // A box standing on the floor from z0 to z1, half sizes hx, hy, its sides and its top;
  // `hides` takes the floor's returns from under it.
  auto box = [&](Point2 at, double hx, double hy, double z0, double z1, bool hides) {
    if (hides) {
      std::erase_if(cloud.points, [&](const CloudPoint& q) {
        return std::abs(q.x - at.x) < hx && std::abs(q.y - at.y) < hy && q.z < 0.2f;
      });
    }
    for (double u = -1.0; u <= 1.0; u += 0.02) {
      for (double z = z0; z <= z1; z += 0.02) {
        add(static_cast<float>(at.x + u * hx), static_cast<float>(at.y - hy), static_cast<float>(z));
        add(static_cast<float>(at.x + u * hx), static_cast<float>(at.y + hy), static_cast<float>(z));
        add(static_cast<float>(at.x - hx), static_cast<float>(at.y + u * hy), static_cast<float>(z));
        add(static_cast<float>(at.x + hx), static_cast<float>(at.y + u * hy), static_cast<float>(z));
      }
      for (double v = -1.0; v <= 1.0; v += 0.02) add(static_cast<float>(at.x + u * hx), static_cast<float>(at.y + v * hy), static_cast<float>(z1));
    }
  };
  const std::vector<Point2> people(open.begin(), open.begin() + 5);
  for (const Point2& p : people) person(p);
  const Point2 cabinet = open[5], prop = open[6], barrier = open[7], tail = open[8];
  box(cabinet, 0.4, 0.4, 0.0, 1.2, true);
  box(prop, 0.05, 0.05, 0.0, 3.4, true);  // a steel prop to the roof, 0.1 m: the floor is seen round it
  box(barrier, 1.5, 0.05, 0.5, 1.1, false);  // a rail on legs, 3 m long: thin, the floor seen under it
  box(tail, 1.5, 0.4, 0.6, 1.0, false);      // a belt conveyor's tail end, 3 x 0.8 m, on legs
  const Point2 pallet = open[9], wide = open[10];
  // Returns a person's height filling sx by sy, the floor seen under them or not.
  auto stack = [&](Point2 at, double sx, double sy, bool hides) {
    if (hides) {
      std::erase_if(cloud.points, [&](const CloudPoint& q) {
        return std::abs(q.x - at.x) < 0.5 * sx && std::abs(q.y - at.y) < 0.5 * sy && q.z < 0.2f;
      });
    }
    for (int k = 0; k < static_cast<int>(4000 * sx * sy); ++k) {
      add(static_cast<float>(at.x + sx * (unit(rng) - 0.5)), static_cast<float>(at.y + sy * (unit(rng) - 0.5)), static_cast<float>(0.3 + 1.45 * unit(rng)));
    }
  };
  stack(pallet, 1.0, 0.5, true);  // a stack of mesh sheets as tall as a person, 1.0 x 0.5 m: its floor hidden
  stack(wide, 1.2, 1.2, false);   // 1.2 m square, the floor seen under it: wider than a person
  write_cloud(file("people.pcd"), cloud.points, CloudEncoding::PcdBinary);

  const ImportResult r = import_cloud(file("people.pcd"), {});
  ImportParams keep;
  keep.max_passer_m2 = 0.0;
  const ImportResult kept = import_cloud(file("people.pcd"), keep);
  const PlanningMap got(r.grid, {});
  int cleared = 0;
  for (const Point2& p : people) {
    EXPECT_FALSE(kept.grid.is_free_at(p)) << "without the rule a person is an obstacle (" << p.x << ", " << p.y << ")";
    cleared += r.grid.is_free_at(p) && got.clearance().at(*r.grid.cell_at(p)) > 0.5;
  }
  std::printf("[ numbers  ] %d of %zu people cleared (%lld cells); IoU %.4f (%.4f kept)\n", cleared, people.size(),
              static_cast<long long>(r.report.passer_cells), test::free_iou(cloud.scanned_truth, r.grid),
              test::free_iou(cloud.scanned_truth, kept.grid));
  EXPECT_EQ(cleared, static_cast<int>(people.size()));
  EXPECT_GT(r.report.passer_cells, 0);
  // Something occupied within a cell of p (the hollow inside of a box's returns may close as free,
  // walled in).
  auto stands = [&](Point2 p) {
    for (double dy = -0.1; dy <= 0.1001; dy += 0.05) {
      for (double dx = -0.1; dx <= 0.1001; dx += 0.05) {
        if (!r.grid.is_free_at({p.x + dx, p.y + dy})) return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(stands(cabinet));
  EXPECT_TRUE(stands(prop));
  EXPECT_TRUE(stands(pallet));
  EXPECT_TRUE(stands(wide));
  for (double along : {-1.0, 0.0, 1.0}) EXPECT_TRUE(stands({barrier.x + along, barrier.y}));
  // The belt's frame (its sides; a flat belt leaves one point a cell, too few for a wall).
  for (double along : {-1.0, 0.0, 1.0}) EXPECT_TRUE(stands({tail.x + along, tail.y + 0.4}));
  // The generator's own clutter (a parked vehicle, ore heaps) stays as it was.
  EXPECT_GE(test::free_iou(cloud.scanned_truth, r.grid), test::free_iou(cloud.scanned_truth, kept.grid) - 0.002);

  // Under a roof 3.2 m up, inside the band over the walls (2.3-3.3 m): the roof, clear of
  // the people under it by a gap, is not something of theirs reaching higher; the prop, up
  // to the roof without a gap, still is.
  for (CloudPoint& q : cloud.points) {
    if (q.z > 2.9f) q.z -= 0.3f;
  }
  write_cloud(file("people_low_roof.pcd"), cloud.points, CloudEncoding::PcdBinary);
  const ImportResult low = import_cloud(file("people_low_roof.pcd"), {});
  const PlanningMap under(low.grid, {});
  int cleared_under = 0;
  for (const Point2& p : people) cleared_under += low.grid.is_free_at(p) && under.clearance().at(*low.grid.cell_at(p)) > 0.5;
  std::printf("[ numbers  ] under a 3.2 m roof: %d of %zu people cleared (%lld cells)\n", cleared_under, people.size(),
              static_cast<long long>(low.report.passer_cells));
  EXPECT_EQ(cleared_under, static_cast<int>(people.size()));
  auto stands_under = [&](Point2 p) {
    for (double dy = -0.1; dy <= 0.1001; dy += 0.05) {
      for (double dx = -0.1; dx <= 0.1001; dx += 0.05) {
        if (!low.grid.is_free_at({p.x + dx, p.y + dy})) return true;
      }
    }
    return false;
  };
  for (const Point2& p : {cabinet, prop, pallet, wide}) EXPECT_TRUE(stands_under(p)) << p.x << ", " << p.y;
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
  // 0.1 m voxels; a 0.1 m grid of it would pass the 64 M cell limit. Under a sanitizer, a
  // coarser grid: the voxels' keys over the extent are the same, and the grid's passes,
  // most of the time there, are the same code on a quarter of the cells.
  p.resolution = test::kUnderSanitizer ? 0.4 : 0.2;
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
