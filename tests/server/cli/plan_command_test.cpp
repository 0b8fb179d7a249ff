#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/nav/route_planner.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "server/cli/commands.hpp"
#include "tests/support/bundled_files.hpp"

namespace drift::cli {
namespace {

using nlohmann::json;
using test::kDemoYaml;
const std::string kMovingAi = std::string(DRIFT_SHARED_DATA_DIR) + "/movingai/";

struct PlanRun {
  int code;
  std::string out, err;
};

PlanRun plan(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_plan(args, out, err);
  return {code, out.str(), err.str()};
}

TEST(PlanCommand, PlansOnTheDemoMapInMetres) {
  const PlanRun r = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("status"), "found");
  ASSERT_GT(j.at("path").size(), 10u);
  EXPECT_GT(j.at("length_m").get<double>(), 70.0);
  EXPECT_EQ(j.at("metrics").at("corner_crossings"), 0);
  EXPECT_GT(j.at("counters").at("opened").get<long>(), j.at("counters").at("closed").get<long>() / 2);
  EXPECT_EQ(j.at("options").at("width_term"), "g");

  // The same plan through the engine directly gives the same path.
  const PlanningMap map(read_ros_map(kDemoYaml), {});
  RoutePlanner planner(map);
  const Route route = planner.plan(Point2{4, 11.5}, Point2{76, 31.5}, improved_search_params());
  ASSERT_EQ(route.path_m.size(), j.at("path").size());
  for (std::size_t i = 0; i < route.path_m.size(); ++i) {
    EXPECT_DOUBLE_EQ(route.path_m[i].x, j.at("path")[i][0].get<double>());
    EXPECT_DOUBLE_EQ(route.path_m[i].y, j.at("path")[i][1].get<double>());
  }
}

TEST(PlanCommand, SmoothsByDefaultAndReportsIt) {
  const PlanRun r = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j.contains("smoothed_path"));
  EXPECT_GT(j.at("smoothed_path").size(), 100u);
  const json& rep = j.at("smoothing");
  EXPECT_NE(rep.at("branch"), "fell_back");
  EXPECT_GE(rep.at("degree").get<int>(), 3);
  EXPECT_LE(rep.at("max_deviation_m").get<double>(), rep.at("d_max_m").get<double>());
  EXPECT_EQ(rep.at("curvature").size(), j.at("smoothed_path").size());
  EXPECT_LT(j.at("smoothed_shape").at("max_curvature").get<double>(), j.at("shape").at("max_curvature").get<double>());
}

TEST(PlanCommand, SmoothOffAndManual) {
  const PlanRun off = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--smooth", "off"});
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_FALSE(json::parse(off.out).contains("smoothed_path"));
  const PlanRun manual = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--smooth", "k=5,s=0.5"});
  ASSERT_EQ(manual.code, 0) << manual.err;
  EXPECT_EQ(json::parse(manual.out).at("smoothing").at("degree"), 5);
  for (const char* bad : {"k=7", "s=-1", "k=3,t=2", "k=", "fancy", "k=3.5"}) {
    const PlanRun b = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--smooth", bad});
    EXPECT_NE(b.code, 0) << bad;
    EXPECT_FALSE(b.err.empty()) << bad;
  }
}

TEST(PlanCommand, CellCoordinatesAndClassicOptions) {
  const PlanRun r = plan({"--map", kMovingAi + "arena.map", "--start", "1,11", "--goal", "4,12", "--cells",
                      "--width-term", "off", "--heuristic", "manhattan"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("options").at("heuristic"), "manhattan");
  // Moving AI grids are abstract: a point robot with no margin.
  EXPECT_EQ(j.at("footprint"), json({{"type", "circle"}, {"radius", 0.0}}));
  EXPECT_EQ(j.at("margin_m"), 0.0);
}

TEST(PlanCommand, TheFootprintIsSpelledOnTheCommandLineAndNamedInTheOutput) {
  const PlanRun rect = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--footprint", "rect:1.0x0.6"});
  ASSERT_EQ(rect.code, 0) << rect.err;
  EXPECT_EQ(json::parse(rect.out).at("footprint"),
            json({{"type", "rectangle"}, {"length", 1.0}, {"width", 0.6}, {"offset", 0.0}}));
  const PlanRun disc = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--footprint", "circle:0.6"});
  ASSERT_EQ(disc.code, 0) << disc.err;
  EXPECT_EQ(json::parse(disc.out).at("footprint").at("type"), "circle");
  const PlanRun poly = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--footprint",
                             "poly:0.6,0;0.3,0.35;-0.5,0.35;-0.5,-0.35;0.3,-0.35"});
  ASSERT_EQ(poly.code, 0) << poly.err;
  EXPECT_EQ(json::parse(poly.out).at("footprint").at("points").size(), 5u);
  // A start with a heading says what it must do first: here it faces away from the route.
  const PlanRun back = plan({"--map", kDemoYaml, "--start", "4,11.5,3.14159", "--goal", "76,31.5"});
  ASSERT_EQ(back.code, 0) << back.err;
  EXPECT_EQ(json::parse(back.out).at("start_manoeuvre").at("kind"), "turn_on_spot");
}

TEST(PlanCommand, BadFootprintsNameTheProblem) {
  auto error = [](const std::string& spelling) {
    const PlanRun r = plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--footprint", spelling});
    return std::make_pair(r.code, r.err);
  };
  EXPECT_EQ(error("rect:1.0").first, 2);
  EXPECT_EQ(error("square:1").first, 2);
  EXPECT_EQ(error("rect:1.0xwide").first, 2);
  auto [code, err] = error("rect:-1x0.6");
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("length must be"), std::string::npos) << err;
  std::tie(code, err) = error("poly:0,0;1,0");
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("at least 3 points"), std::string::npos) << err;
  std::tie(code, err) = error("poly:-1,-1;1,0;-1,1;-0.5,0");
  EXPECT_NE(err.find("not convex"), std::string::npos) << err;
  std::tie(code, err) = error("poly:-1,-1;1,1;1,-1;-1,1");
  EXPECT_NE(err.find("self-intersecting"), std::string::npos) << err;
  std::tie(code, err) = error("poly:-1,0;0,0;1,0");
  EXPECT_NE(err.find("zero area"), std::string::npos) << err;
  EXPECT_EQ(plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--footprint", "circle:0.5", "--radius", "0.5"})
                .code,
            2);
}

TEST(PlanCommand, ScenarioFileMatchesThePublishedLengths) {
  const PlanRun r = plan({"--scen", kMovingAi + "arena.map.scen"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("scenarios"), j.at("matched"));
  EXPECT_GT(j.at("scenarios").get<int>(), 100);
  EXPECT_GT(j.at("mean_us_per_query").get<double>(), 0.0);
}

TEST(PlanCommand, HierarchicalSearchNamesItsRoadways) {
  std::ostringstream out, err;
  ASSERT_EQ(run_plan({"--map", test::bundled_map_file("mine_b.yaml"), "--start", "4.05,12.55", "--goal", "195.95,82.05",
                      "--search", "hierarchical", "--smooth", "off"},
                     out, err),
            0)
      << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["search_mode"], "hierarchical");
  EXPECT_GT(j["roadways"].size(), 3u);
  std::ostringstream out2, err2;
  EXPECT_EQ(run_plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--search", "up"},
                     out2, err2),
            2);
  EXPECT_NE(err2.str().find("--search must be"), std::string::npos);
}

TEST(PlanCommand, StartInAWallIsAStatusNotACrash) {
  const PlanRun r = plan({"--map", kDemoYaml, "--start", "1,1", "--goal", "76,31.5"});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(json::parse(r.out).at("status"), "start_blocked");
}

TEST(PlanCommand, StartOutsideTheMap) {
  const PlanRun r = plan({"--map", kDemoYaml, "--start", "-5,1", "--goal", "76,31.5"});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(json::parse(r.out).at("status"), "start_outside_map");
}

TEST(PlanCommand, BadInputGivesAClearError) {
  EXPECT_EQ(plan({"--map", kDemoYaml, "--start", "5,17"}).code, 2);
  EXPECT_NE(plan({"--map", kDemoYaml, "--start", "5,17"}).err.find("--goal"), std::string::npos);
  const PlanRun h = plan({"--map", kDemoYaml, "--start", "5,17", "--goal", "7,7", "--heuristic", "astar"});
  EXPECT_EQ(h.code, 2);
  EXPECT_NE(h.err.find("--heuristic"), std::string::npos);
  const PlanRun l = plan({"--map", kDemoYaml, "--start", "5,17", "--goal", "7,7", "--lambda", "-1"});
  EXPECT_EQ(l.code, 1);
  EXPECT_NE(l.err.find("lambda"), std::string::npos);
  const PlanRun missing = plan({"--map", "/nonexistent/x.yaml", "--start", "5,17", "--goal", "7,7"});
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(json::parse(missing.err).at("error").at("code"), "not_found");
  const PlanRun ext = plan({"--map", kDemoYaml + ".txt", "--start", "5,17", "--goal", "7,7"});
  EXPECT_EQ(ext.code, 1);
  EXPECT_NE(ext.err.find(".yaml"), std::string::npos);
  const PlanRun big = plan({"--map", kDemoYaml, "--start", "5,17", "--goal", "7,7", "--max-cells", "1000"});
  EXPECT_EQ(big.code, 1);
  EXPECT_EQ(json::parse(big.err).at("error").at("code"), "too_large");
  const PlanRun nan = plan({"--map", kDemoYaml, "--start", "nan,17", "--goal", "7,7"});
  EXPECT_EQ(nan.code, 2);
}

}  // namespace
}  // namespace drift::cli
