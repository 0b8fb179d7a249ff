#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/grid/ros_map_io.hpp"
#include "server/cli/commands.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift::cli {
namespace {

namespace fs = std::filesystem;

TEST(GenerateCommand, WritesAMapThatLoads) {
  const test::ScopedDir scoped("gen");
  const fs::path& dir = scoped.path();
  std::ostringstream out, err;
  const std::string yaml = (dir / "g.yaml").string();
  ASSERT_EQ(run_generate({"-o", yaml, "--size", "60x40", "--seed", "9", "--image", "png"}, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j.at("width"), 600);
  const OccupancyGrid g = read_ros_map(yaml);
  EXPECT_EQ(g.height(), 400);
  EXPECT_TRUE(fs::exists(dir / "g.png"));
}

TEST(GenerateCommand, AMineLevelAtItsSize) {
  const test::ScopedDir scoped("gen_level");
  const fs::path& dir = scoped.path();
  std::ostringstream out, err;
  const std::string yaml = (dir / "level.yaml").string();
  ASSERT_EQ(run_generate({"-o", yaml, "--mine-level", "--size", "400x200", "--resolution", "0.2", "--seed", "3", "--image", "png"}, out, err), 0)
      << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j.at("width"), 2000);
  EXPECT_EQ(j.at("height"), 1000);
  EXPECT_GT(j.at("roadways").get<int>(), 30);
  EXPECT_LT(j.at("free_fraction").get<double>(), 0.35);  // mostly rock
  EXPECT_EQ(read_ros_map(yaml).width(), 2000);
  // Too small for a level: a clear error.
  std::ostringstream out2, err2;
  EXPECT_EQ(run_generate({"-o", yaml, "--mine-level", "--size", "100x50"}, out2, err2), 1);
  EXPECT_NE(err2.str().find("200-20000 m"), std::string::npos) << err2.str();
}

TEST(GenerateCommand, BadArgumentsAreRejected) {
  std::ostringstream out, err;
  EXPECT_EQ(run_generate({"--size", "60x40"}, out, err), 2);
  EXPECT_EQ(run_generate({"-o", "/tmp/x.yaml", "--size", "60by40"}, out, err), 2);
  EXPECT_EQ(run_generate({"-o", "/tmp/x.yaml", "--size", "1x1"}, out, err), 1);
  EXPECT_EQ(run_generate({"-o", "/tmp/x.yaml", "--resolution", "0"}, out, err), 1);
  EXPECT_EQ(run_generate({"-o", "/nonexistent/dir/x.yaml"}, out, err), 1);
  EXPECT_NE(err.str().find("cannot create"), std::string::npos);
}

}  // namespace
}  // namespace drift::cli
