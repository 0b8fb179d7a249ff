// The import on real handheld lidar scans of an underground mine (Jinchuan, from the
// Mine_PCR dataset; tests/data/jinchuan/README.md), against floor outlines traced by hand
// from top-down renders of the raw points, independently of the importer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/cloud/cloud_import.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/nav/route_planner.hpp"

namespace drift {
namespace {

const std::string kData = std::string(DRIFT_MAPS_DIR) + "/../tests/data/jinchuan/";

struct Outline {
  std::vector<std::vector<Point2>> polygons;
  Point2 ends[2];
};

Outline read_outline(const std::string& name) {
  std::ifstream in(kData + name + ".outline.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  Outline o;
  for (const auto& poly : j.at("polygons")) {
    o.polygons.emplace_back();
    for (const auto& v : poly) o.polygons.back().push_back({v.at(0).get<double>(), v.at(1).get<double>()});
  }
  for (int k = 0; k < 2; ++k) o.ends[k] = {j.at("ends").at(k).at(0).get<double>(), j.at("ends").at(k).at(1).get<double>()};
  return o;
}

bool inside(const Outline& o, Point2 p) {
  bool in = false;
  for (const auto& poly : o.polygons) {
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const Point2 a = poly[i], b = poly[j];
      if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
  }
  return in;
}

struct Scored {
  double iou = 0.0;
  bool joined = false;
  double rise = 0.0;  // the imported level's floor, lowest to highest [m]
  ImportReport report;
};

// IoU of free space against the outline, over the cells within `window` m of the outline:
// the outlines close side openings across their mouths, and what lies beyond them is not
// judged.
// `ends`: where to drive between, on the outline's centre line; the outline's own when null.
Scored score(const std::string& name, double window, const Point2* ends = nullptr) {
  Outline o = read_outline(name);
  if (ends) o.ends[0] = ends[0], o.ends[1] = ends[1];
  const ImportResult r = import_cloud(kData + name + ".pcd", {});
  const OccupancyGrid& g = r.grid;
  OccupancyGrid reference(g.width(), g.height(), g.resolution(), g.origin(), CellState::Occupied);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (inside(o, g.centre_of({x, y}))) reference.set({x, y}, CellState::Free);
    }
  }
  // Distance to the outline's floor: a field over the cells outside it.
  OccupancyGrid outside(g.width(), g.height(), g.resolution(), g.origin(), CellState::Free);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (reference.is_free({x, y})) outside.set({x, y}, CellState::Occupied);
    }
  }
  const DistanceField near(outside);
  long long both = 0, ref_only = 0, imported_only = 0;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const bool a = reference.is_free({x, y}), b = g.is_free({x, y});
      if (!a && near.at({x, y}) > window) continue;
      both += a && b;
      ref_only += a && !b;
      imported_only += !a && b;
    }
  }
  Scored s;
  s.report = r.report;
  s.iou = static_cast<double>(both) / static_cast<double>(both + ref_only + imported_only);
  const PlanningMap map(g, {});
  RoutePlanner planner(map);
  const Route route = planner.plan(o.ends[0], o.ends[1], RouteOptions{});
  s.joined = route.search.status == SearchStatus::Found;
  s.rise = r.report.levels[static_cast<std::size_t>(r.report.level)].z_max - r.report.levels[static_cast<std::size_t>(r.report.level)].z_min;
  std::printf("[ numbers  ] %s: IoU %.3f within %.1f m of the outline (%lld both, %lld outline only, %lld imported only); "
              "ends %s, %.1f m; grade p50 %.1f p95 %.1f deg, %lld steep patches; floor %.1f to %.1f m; %lld stray, %lld isolated; "
              "%lld cells of people passing, %lld of specks cleared\n",
              name.c_str(), s.iou, window, both, ref_only, imported_only, s.joined ? "joined" : "NOT joined",
              route.search.length_m, r.report.grade_p50_deg, r.report.grade_p95_deg, static_cast<long long>(r.report.steep_patches),
              r.report.levels[0].z_min, r.report.levels[0].z_max, static_cast<long long>(r.report.stray_points),
              static_cast<long long>(r.report.isolated_points), static_cast<long long>(r.report.passer_cells),
              static_cast<long long>(r.report.speck_cells));
  return s;
}

TEST(RealScan, AGentleGradeDriftWithCrosscutsJoinsItsEndsAndMatchesItsOutline) {
  // The drift's ends on the outline's centre line, 56 m apart. West of x = 10 stand
  // equipment and the thin returns of the person carrying the scanner, and the outline's
  // east end is 0.3 m from an object by the wall: neither is floor the robot can stand on.
  const Point2 ends[2] = {{10.0, -0.80}, {66.0, -11.36}};
  const Scored s = score("2025-04-21-11-04-46", 1.0, ends);
  EXPECT_TRUE(s.joined);
  EXPECT_GE(s.iou, 0.75);
}

TEST(RealScan, ADriftUpARampIsFollowedAndMatchesItsOutline) {
  // The drift's ends on the outline's centre line. West of x = 20 a band of returns of a
  // person's height, 1.3 m thick, crosses the drift from wall to wall (kept: thicker than a
  // person), and the scan begins with the operator standing at the outline's west end; the
  // outline's east end is 0.1 m from an object at the junction.
  const Point2 ends[2] = {{24.0, -1.0}, {190.0, -49.2}};
  const Scored s = score("2025-05-13-10-25-38", 1.0, ends);
  // The floor climbs the ramp and stays one level (one plane lost it: a third of the drift).
  EXPECT_GE(s.rise, 20.0);
  // The people seen along the drift as the scanner went by are cleared (with them it was
  // IoU 0.64).
  EXPECT_GE(s.iou, 0.75);
  EXPECT_GT(s.report.passer_cells, 10000);
  // Up the ramp for the chassis, at the default 15 degree limit. The ramp's steepest grade is
  // 15-17 degrees over the north half of the drift at x = 125-128 m and x = 141-146 m (it
  // rises along x, the drift runs 23 degrees off it); the south half, 13-15 degrees, is the
  // way. It was closed by things taken for floor where their own floor was hidden (one 1.0 m
  // over the floor round it read the ramp at x = 115 m as 15-20 degrees wall to wall), by
  // people under a roof 3.3 m up (the roof taken for something standing over them) and by
  // people beside the steep ground (measured with it, too large to be a person).
  EXPECT_TRUE(s.joined);
}

// The raster holds its layers a window at a time. Cut into windows with cores of 64 and 155
// cells (at least two thirds of the rules' reach), so that seams cross the drift every 12.8
// and 31 m and cut through the people and specks the clean-up clears, each real scan makes
// the same grid, cell for cell, as in one window.
TEST(RealScan, TheRasterCutIntoWindowsMakesTheWholeGridsCells) {
  struct Case {
    const char* name;
    double max_passer_m2;
    int reach;  // the rules' reach at 0.2 m, cells each side of a core
  };
  // The 75 m drift is narrower than a window at the default 8 m^2, so it is cut at 2 m^2.
  for (const Case& c : {Case{"2025-04-21-11-04-46", 2.0, 82}, Case{"2025-05-13-10-25-38", 8.0, 232}}) {
    ImportParams p;
    p.resolution = 0.2;
    p.max_passer_m2 = c.max_passer_m2;
    const ImportResult whole = import_cloud(kData + c.name + ".pcd", p);
    ASSERT_LT(std::max(whole.grid.width(), whole.grid.height()), p.raster_window) << c.name << ": one window";
    p.raster_window = 2 * c.reach + 64;
    const ImportResult cut = import_cloud(kData + c.name + ".pcd", p);
    ASSERT_GT(whole.grid.width(), p.raster_window) << c.name << ": windows side by side";
    EXPECT_EQ(cut.grid.cells().dense(), whole.grid.cells().dense()) << c.name;
    EXPECT_EQ(cut.grid.counts(), whole.grid.counts()) << c.name;
    EXPECT_GT(whole.report.passer_cells, 100) << c.name;
    EXPECT_GT(whole.report.speck_cells, 0) << c.name;
    EXPECT_EQ(cut.report.passer_cells, whole.report.passer_cells) << c.name;
    EXPECT_EQ(cut.report.speck_cells, whole.report.speck_cells) << c.name;
    std::printf("%s at 0.2 m: %d x %d cells; %lld cleared as passers, %lld as specks, cut as whole\n", c.name, whole.grid.width(),
                whole.grid.height(), static_cast<long long>(whole.report.passer_cells), static_cast<long long>(whole.report.speck_cells));
  }
}

}  // namespace
}  // namespace drift
