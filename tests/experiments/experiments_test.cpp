// `drift experiments` on a small run (2 maps, one of them imported from a cloud): its rows
// redone by direct engine calls, its summary and CSV checked against its rows, its report
// checked for the tables and every claim.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "experiments/experiment_runner.hpp"
#include "experiments/report_format.hpp"
#include "experiments/report_summary.hpp"
#include "experiments/report_writer.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/core/polyline.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/nav/random_pairs.hpp"
#include "engine/nav/scenario_generator.hpp"
#include "engine/nav/simulation.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift::experiments {
namespace {

const std::string kMaps = DRIFT_MAPS_DIR;

class ExperimentsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ExperimentConfig c;
    c.maps = {kMaps + "/demo.yaml", kMaps + "/demo_cloud.pcd"};
    c.pairs = 4;
    c.dwa_scenarios = 2;
    c.threads = 2;
    results_ = new ExperimentResults(run_experiments(c));
  }
  static void TearDownTestSuite() {
    delete results_;
    results_ = nullptr;
  }
  static const ExperimentResults& res() { return *results_; }
  static std::size_t map_index(const std::string& name) {
    for (std::size_t i = 0; i < res().maps.size(); ++i)
      if (res().maps[i].name == name) return i;
    ADD_FAILURE() << "no map " << name;
    return 0;
  }

 private:
  static ExperimentResults* results_;
};
ExperimentResults* ExperimentsTest::results_ = nullptr;

TEST_F(ExperimentsTest, RunsEveryExperimentOnBothMapsWithTheCloudImported) {
  ASSERT_EQ(res().maps.size(), 2u);
  EXPECT_FALSE(res().maps[0].imported);
  EXPECT_TRUE(res().maps[1].imported);
  EXPECT_GT(res().maps[1].import_report.free_cells, 0);
  // 4 heuristics and 6 variants on the showcase route and 4 pairs; 3 controllers on 2 scenarios.
  EXPECT_EQ(res().heuristics.size(), 2u * 5 * 4);
  EXPECT_EQ(res().ablation.size(), 2u * 5 * 6);
  EXPECT_EQ(res().smoothing.size(), 2u * 4);
  EXPECT_EQ(res().dwa.size(), 2u * 2 * 10);  // 3 controllers x 2 footprints, the oracle, 3 with yielding agents
  for (const HeuristicRow& r : res().heuristics) EXPECT_TRUE(r.found) << r.map << " " << r.pair;
}

TEST_F(ExperimentsTest, HeuristicRowsMatchDirectSearchesOnTheSeededPairs) {
  for (std::size_t m = 0; m < res().maps.size(); ++m) {
    const PlanningMap& map = *res().maps[m].map;
    const auto pairs = random_pairs(map, 4, route_pair_seed(res().config, m), 10.0);
    RoutePlanner planner(map);
    for (const HeuristicRow& row : res().heuristics) {
      if (row.map != res().maps[m].name || row.pair < 0) continue;
      ASSERT_LT(row.pair, 4);
      EXPECT_EQ(row.start, pairs[row.pair].first);
      EXPECT_EQ(row.goal, pairs[row.pair].second);
      SearchParams p;
      p.corner_rule = false;
      p.width_term = WidthTerm::Off;
      p.lambda = 0.0;
      for (Heuristic h : {Heuristic::Euclidean, Heuristic::Manhattan, Heuristic::Chebyshev, Heuristic::Octile})
        if (to_string(h) == row.heuristic) p.heuristic = h;
      const Route r = planner.plan(row.start, row.goal, p);
      EXPECT_EQ(row.search_nodes, r.search.counters.opened) << row.map << " " << row.pair << " " << row.heuristic;
      EXPECT_EQ(row.extended_nodes, r.search.counters.closed);
      EXPECT_DOUBLE_EQ(row.length_m, r.search.length_m);
      EXPECT_EQ(row.inflection_points, r.metrics.inflection_points);
    }
  }
}

TEST_F(ExperimentsTest, DriftsDefaultRouteRowsMatchADirectPlanWithDefaultOptions) {
  const std::size_t m = map_index("demo");
  const PlanningMap& map = *res().maps[m].map;
  RoutePlanner planner(map);
  std::map<int, std::pair<Cell, Cell>> ends;
  for (const HeuristicRow& h : res().heuristics)
    if (h.map == "demo") ends[h.pair] = {h.start, h.goal};
  int checked = 0;
  for (const AblationRow& row : res().ablation) {
    if (row.map != "demo" || row.variant != "corner+g+smooth") continue;
    const auto [a, b] = ends.at(row.pair);
    const Route r = planner.plan(a, b, RouteOptions{});  // the server's default route
    ASSERT_EQ(r.search.status, SearchStatus::Found);
    const PathMetrics along = measure_polyline(r.smoothed.points, map.grid(), map.clearance(), map.roadway_width());
    EXPECT_DOUBLE_EQ(row.length_m, along.length_m);
    EXPECT_NEAR(row.length_m, route_length(r.smoothed.points), 0.01);
    EXPECT_DOUBLE_EQ(row.mean_centre_offset_m, along.mean_centre_offset_m);
    EXPECT_DOUBLE_EQ(row.min_clearance_m, along.min_clearance_m);
    EXPECT_EQ(row.sharp_turns, r.smoothed_shape.sharp_turns);
    EXPECT_EQ(row.corner_crossings, 0);
    EXPECT_EQ(row.inflection_points, r.metrics.inflection_points);
    ++checked;
  }
  EXPECT_EQ(checked, 5);
  for (const SmoothingRow& s : res().smoothing) {
    EXPECT_GE(s.degree, 3);
    EXPECT_LE(s.degree, 5);
    EXPECT_LE(s.max_deviation_m, s.d_max_m + 1e-9) << s.map << " " << s.pair;
  }
}

TEST_F(ExperimentsTest, TheFirstDwaScenarioIsRedoneByADirectSimulation) {
  const ExperimentConfig& c = res().config;
  for (std::size_t m = 0; m < res().maps.size(); ++m) {
    const PlanningMap& map = *res().maps[m].map;
    RoutePlanner planner(map);
    // The runner's scenario 0: the first candidate pair whose improved route is at most 90 m.
    Scenario s;
    std::vector<Point2> route;
    for (const auto& [a, b] : random_pairs(map, 8 * c.dwa_scenarios, dwa_pair_seed(c, m), 40.0, 70.0)) {
      s = Scenario{};
      const Point2 start = map.grid().centre_of(a);
      s.start = {start.x, start.y, 0.0};
      s.goal = map.grid().centre_of(b);
      route = Simulation::plan_global_route(map, s, SimulationParams{});
      if (!route.empty() && route_length(route) <= 90.0) break;
    }
    ASSERT_FALSE(route.empty());
    const Scenario obstacles = random_agent_scenario(map, route, dwa_obstacle_seed(c, m, 0), AgentBehaviour::NonReactive);
    s.statics = obstacles.statics;
    s.agents = obstacles.agents;
    s.start.theta = heading_along(route, 0.5);
    Simulation sim(map, s, SimulationParams{});  // plans its own route, as the server does
    while (!sim.done()) sim.step();
    const RunMetrics direct = sim.metrics();
    const DwaRow* row = nullptr;
    for (const DwaRow& r : res().dwa)
      if (r.map == res().maps[m].name && r.scenario == 0 && r.controller == "improved" && r.footprint == "rectangle" &&
          r.agents == "non_reactive")
        row = &r;
    ASSERT_NE(row, nullptr);
    EXPECT_EQ(row->status, to_string(direct.status)) << res().maps[m].name;
    EXPECT_DOUBLE_EQ(row->time_to_goal_s, direct.time_to_goal_s);
    EXPECT_DOUBLE_EQ(row->mean_deviation_m, direct.mean_deviation_m);
    EXPECT_DOUBLE_EQ(row->w_std, direct.w_std);
    EXPECT_DOUBLE_EQ(row->route_length_m, route_length(route));
  }
}

// The tracked-chassis issue's regression: a run never ends blocked where it started.
TEST_F(ExperimentsTest, NoRunEndsBlockedWithoutHavingMoved) {
  int rectangle_runs = 0;
  for (const DwaRow& r : res().dwa) {
    if (r.status == "blocked") {
      EXPECT_GE(r.distance_m, 0.1) << r.map << " scenario " << r.scenario << " " << r.controller;
    }
    rectangle_runs += r.footprint == "rectangle" && r.status != "not_run";
  }
  EXPECT_EQ(rectangle_runs, 2 * 2 * 7);
}

// The BARN score: 0 unless reached, and at most 1/2 (a run can at best drive its route at v_max).
TEST_F(ExperimentsTest, EveryRunIsScoredAndEveryScenarioHasItsSurvivability) {
  for (const DwaRow& r : res().dwa) {
    if (r.status == "not_run") continue;
    if (r.status != "reached") EXPECT_EQ(r.barn_score, 0.0);
    else EXPECT_GT(r.barn_score, 0.0);
    EXPECT_LE(r.barn_score, 0.5 + 1e-12);
    EXPECT_GT(r.survivability_s, 0.0);
    if (r.status == "reached") {
      const double ideal = r.route_length_m / RobotParams{}.v_max;
      EXPECT_NEAR(r.barn_score, ideal / std::clamp(r.time_to_goal_s, 2 * ideal, 8 * ideal), 1e-12);
    }
  }
}

TEST_F(ExperimentsTest, SummaryMeansAreTheMeansOfTheRows) {
  const ReportSummary s = summarise(res());
  ASSERT_EQ(s.heuristics.size(), 2u * 4);
  for (const HeuristicSummary& h : s.heuristics) {
    double sum = 0.0;
    int n = 0;
    for (const HeuristicRow& r : res().heuristics)
      if (r.map == h.map && r.heuristic == h.heuristic && r.pair >= 0) sum += r.search_nodes, ++n;
    ASSERT_EQ(n, 4);
    EXPECT_EQ(h.search_nodes.n, 4);
    EXPECT_NEAR(h.search_nodes.mean, sum / n, 1e-9) << h.map << " " << h.heuristic;
    EXPECT_EQ(h.showcase.pair, -1);
  }
  for (const DwaSummary& d : s.dwa) {
    int runs = 0, reached = 0;
    for (const DwaRow& r : res().dwa)
      if (r.map == d.map && r.controller == d.controller && r.footprint == d.footprint && r.agents == d.agents &&
          r.status != "not_run")
        ++runs, reached += r.status == "reached";
    EXPECT_EQ(d.runs, runs);
    EXPECT_EQ(d.reached, reached);
  }
  const Spread sp = spread_of({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(sp.mean, 2.5);
  EXPECT_DOUBLE_EQ(sp.median, 2.5);
  EXPECT_DOUBLE_EQ(sp.min, 1.0);
  EXPECT_DOUBLE_EQ(sp.max, 4.0);
  EXPECT_NEAR(sp.sd, std::sqrt(5.0 / 3.0), 1e-12);  // sample standard deviation
}

// Splits an RFC 4180 CSV text into rows of fields (quoted fields may hold commas).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (ch == '"') quoted = false;
      else field += ch;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      rows.back().push_back(field), field.clear();
    } else if (ch == '\n') {
      rows.back().push_back(field), field.clear();
      rows.emplace_back();
    } else {
      field += ch;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST_F(ExperimentsTest, CsvFilesHoldEveryRow) {
  std::map<std::string, std::string> files;
  for (const auto& [name, text] : csv_files(res())) files[name] = text;
  ASSERT_EQ(files.size(), 5u);
  const auto heur = parse_csv(files.at("heuristics.csv"));
  ASSERT_EQ(heur.size(), res().heuristics.size() + 1);
  const auto& header = heur[0];
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(col("search_nodes"), header.size());
  for (std::size_t i = 0; i < res().heuristics.size(); ++i) {
    ASSERT_EQ(heur[i + 1].size(), header.size());
    EXPECT_EQ(heur[i + 1][col("map")], res().heuristics[i].map);
    EXPECT_EQ(std::stoll(heur[i + 1][col("search_nodes")]), res().heuristics[i].search_nodes);
    EXPECT_NEAR(std::stod(heur[i + 1][col("length_m")]), res().heuristics[i].length_m, 1e-3);
  }
  const auto dwa = parse_csv(files.at("dwa.csv"));
  EXPECT_EQ(dwa.size(), res().dwa.size() + 1);
  const auto maps = parse_csv(files.at("maps.csv"));
  ASSERT_EQ(maps.size(), 3u);
  EXPECT_EQ(maps[2][0], "demo_cloud");
  EXPECT_EQ(parse_csv(files.at("ablation.csv")).size(), res().ablation.size() + 1);
  EXPECT_EQ(parse_csv(files.at("smoothing.csv")).size(), res().smoothing.size() + 1);
}

TEST_F(ExperimentsTest, ReportHasTheTablesEveryClaimAndItsPictures) {
  const test::ScopedDir scoped("experiments_report");
  const std::filesystem::path dir = scoped.path() / "report";
  const std::string report = write_report(res(), dir.string(), "drift experiments --pairs 4");
  std::ifstream in(report);
  std::stringstream text;
  text << in.rdbuf();
  const std::string md = text.str();
  for (const char* heading : {"## Maps", "## Table 1", "## Classic A* with the improvements", "## Adaptive smoothing",
                              "## DWA", "## The paper's claims, checked"})
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  const ReportSummary s = summarise(res());
  EXPECT_GE(s.claims.size(), 10u);
  for (const ClaimCheck& c : s.claims) {
    EXPECT_NE(md.find("| " + c.claim + " | **" + c.verdict() + "** |"), std::string::npos) << c.claim;
    EXPECT_EQ(c.maps, 2) << c.claim;
  }
  // The figures in the tables are the summary's.
  EXPECT_NE(md.find(mean_sd(s.heuristics[0].search_nodes, 0)), std::string::npos);
  EXPECT_NE(md.find(mean_sd(s.ablation[0].mean_centre_offset_m, 2)), std::string::npos);
  for (const char* f : {"pictures/demo_width.png", "pictures/demo_routes.png", "pictures/demo_cloud_dwa.png",
                        "pictures/demo_cloud_velocity.svg", "csv/heuristics.csv"}) {
    EXPECT_TRUE(std::filesystem::file_size(dir / f) > 0) << f;
    if (std::string(f).rfind("pictures/", 0) == 0) {
      EXPECT_NE(md.find(f), std::string::npos) << f;
    }
  }
}

TEST(ExperimentConfig, BadConfigurationsAreRejected) {
  ExperimentConfig c;
  EXPECT_THROW(c.validate(), EngineError);  // no map
  c.maps = {kMaps + "/demo.yaml"};
  EXPECT_NO_THROW(c.validate());
  c.pairs = -1;
  EXPECT_THROW(c.validate(), EngineError);
  c.pairs = 2;
  c.threads = 0;
  EXPECT_THROW(c.validate(), EngineError);
  c.threads = 1;
  c.min_pair_distance_m = std::nan("");
  EXPECT_THROW(c.validate(), EngineError);
  c.min_pair_distance_m = 10.0;
  c.maps = {kMaps + "/no_such_map.yaml"};
  try {
    run_experiments(c);
    ADD_FAILURE() << "a missing map ran";
  } catch (const EngineError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_map"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace drift::experiments
