#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server/cli/commands.hpp"
#include "tests/support/scoped_dir.hpp"
#include "tests/support/bundled_files.hpp"

namespace drift::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::kDemoYaml;

struct SimRun {
  int code;
  std::string out, err;
};

SimRun simulate(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_simulate(args, out, err);
  return {code, out.str(), err.str()};
}

class SimulateCommand : public ::testing::Test {
 protected:
  std::string file(const std::string& name) const { return dir_.file(name); }
  test::ScopedDir dir_{"sim"};
};

TEST_F(SimulateCommand, ReachesTheGoalAndWritesEveryFrame) {
  const SimRun r = simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--frames", file("f.jsonl")});
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m.at("status"), "reached");
  EXPECT_GT(m.at("min_obstacle_distance_m").get<double>(), 0.0);
  std::ifstream in(file("f.jsonl"));
  std::string line;
  int frames = 0;
  json last;
  while (std::getline(in, line)) {
    last = json::parse(line);
    ASSERT_TRUE(last.contains("t") && last.contains("pose") && last.contains("v") && last.contains("w"));
    ASSERT_TRUE(last.at("pose").contains("theta"));
    ++frames;
  }
  EXPECT_EQ(frames, m.at("steps").get<int>() + 1);  // the last frame is the arrival
  EXPECT_EQ(last.at("status"), "reached");
}

TEST_F(SimulateCommand, ObstaclesFromAFileAndTheClassicController) {
  std::ofstream(file("obs.json")) << R"({"moving": [{"position": [30, 14], "radius": 0.35, "velocity": [-0.5, 0]}],
                                         "static": [{"circle": [50, 16], "radius": 0.5}]})";
  const SimRun r = simulate({"--map", kDemoYaml, "--start", "4,11.5,0", "--goal", "76,31.5", "--obstacles", file("obs.json"),
                             "--dwa", "classic"});
  ASSERT_NE(r.code, 1) << r.err;
  const json m = json::parse(r.out);
  EXPECT_EQ(m.at("dwa"), "classic");
  EXPECT_EQ(m.at("predict"), false);
}

TEST_F(SimulateCommand, BadInputGivesClearErrors) {
  EXPECT_EQ(simulate({"--map", kDemoYaml, "--start", "1,1", "--goal", "76,31.5"}).code, 1);  // in a wall
  EXPECT_NE(simulate({"--map", kDemoYaml, "--start", "1,1", "--goal", "76,31.5"}).err.find("footprint does not fit"),
            std::string::npos);
  EXPECT_EQ(simulate({"--map", kDemoYaml, "--start", "4,11.5,x", "--goal", "76,31.5"}).code, 2);
  EXPECT_EQ(simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--dwa", "fancy"}).code, 2);
  std::ofstream(file("bad.json")) << R"({"moving": [{"position": [30, "x"]}]})";
  const SimRun bad = simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--obstacles", file("bad.json")});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("obstacles.moving[0].position"), std::string::npos) << bad.err;
  std::ofstream(file("extra.json")) << R"({"static": [{"circle": [30, 14], "radius": 1, "colour": "red"}]})";
  const SimRun extra = simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--obstacles", file("extra.json")});
  EXPECT_EQ(extra.code, 1);
  EXPECT_NE(extra.err.find("unknown field"), std::string::npos) << extra.err;
  std::ofstream(file("nan.json")) << R"({"static": [{"circle": [30, 14], "radius": -1}]})";
  EXPECT_EQ(simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--obstacles", file("nan.json")}).code, 1);
  std::ofstream(file("broken.json")) << R"({"static": [)";
  const SimRun broken = simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--obstacles", file("broken.json")});
  EXPECT_EQ(broken.code, 1);
  EXPECT_NE(broken.err.find("not valid JSON"), std::string::npos);
  EXPECT_EQ(simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--radius", "-1"}).code, 1);
  const SimRun margin = simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5", "--margin", "-0.1"});
  EXPECT_EQ(margin.code, 1);
  EXPECT_NE(margin.err.find("margin must be"), std::string::npos) << margin.err;
}

TEST_F(SimulateCommand, NamesTheFootprintItDrove) {
  const SimRun r = simulate({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "20,11", "--footprint", "rect:0.8x0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("footprint").at("length"), 0.8);
}

}  // namespace
}  // namespace drift::cli
