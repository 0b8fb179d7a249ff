#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/grid/ros_map_io.hpp"
#include "server/cli/commands.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(ImportCommand, BundledDemoCloudBecomesAMapThatPlans) {
  const test::ScopedDir scoped("import");
  const fs::path& dir = scoped.path();
  const std::string yaml = (dir / "demo_cloud.yaml").string();
  std::ostringstream out, err;
  ASSERT_EQ(run_import({std::string(DRIFT_MAPS_DIR) + "/demo_cloud.pcd", "-o", yaml}, out, err), 0) << err.str();
  const json report = json::parse(out.str());
  EXPECT_LT(report.at("levelled_tilt_deg").get<double>(), 0.5);
  EXPECT_GT(report.at("free_cells").get<long>(), 10000);
  EXPECT_NE(err.str().find("raster done, 100 %"), std::string::npos);  // progress on stderr
  const OccupancyGrid g = read_ros_map(yaml);
  EXPECT_EQ(g.width(), report.at("width").get<int>());
  std::ostringstream pout, perr;
  EXPECT_EQ(run_plan({"--map", yaml, "--start", "6,11.5", "--goal", "74,31.5"}, pout, perr), 0) << pout.str() << perr.str();
}

TEST(ImportCommand, BadArgumentsAndFiles) {
  std::ostringstream out, err;
  EXPECT_EQ(run_import({"-o", "/tmp/x.yaml"}, out, err), 2);
  EXPECT_EQ(run_import({std::string(DRIFT_MAPS_DIR) + "/demo_cloud.pcd"}, out, err), 2);
  EXPECT_EQ(run_import({"/nonexistent.pcd", "-o", "/tmp/x.yaml"}, out, err), 1);
  const std::string cloud = std::string(DRIFT_MAPS_DIR) + "/demo_cloud.pcd";
  std::ostringstream e1, e2, e3;
  EXPECT_NE(run_import({cloud, "-o", "/tmp/x.yaml", "--up", "sideways"}, out, e1), 0);
  EXPECT_NE(e1.str().find("up must be"), std::string::npos) << e1.str();
  EXPECT_EQ(run_import({cloud, "-o", "/tmp/x.yaml", "--level", "1.5"}, out, e2), 2) << e2.str();
  std::ostringstream e4;
  EXPECT_EQ(run_import({cloud, "-o", "/tmp/x.yaml", "--neighbours", "4294967297"}, out, e4), 2) << e4.str();
  EXPECT_NE(run_import({cloud, "-o", "/tmp/x.yaml", "--max-slope", "80"}, out, e3), 0);
  EXPECT_NE(e3.str().find("max_slope"), std::string::npos) << e3.str();
  for (const char* bad : {"-1", "nan", "25"}) {
    std::ostringstream e5;
    EXPECT_NE(run_import({cloud, "-o", "/tmp/x.yaml", "--max-passer", bad}, out, e5), 0) << bad;
    EXPECT_TRUE(e5.str().find("max_passer_m2") != std::string::npos || e5.str().find("--max-passer") != std::string::npos) << bad << ": " << e5.str();
  }
  // A grid over the cell limit is refused, naming it; a limit that is no number is a usage error.
  std::ostringstream e6, e7;
  EXPECT_EQ(run_import({cloud, "-o", "/tmp/x.yaml", "--max-cells", "100000"}, out, e6), 1);
  EXPECT_NE(e6.str().find("over the limit of 100000"), std::string::npos) << e6.str();
  EXPECT_EQ(run_import({cloud, "-o", "/tmp/x.yaml", "--max-cells", "0"}, out, e7), 2) << e7.str();
  EXPECT_EQ(run_import({std::string(DRIFT_MAPS_DIR) + "/demo.yaml", "-o", "/tmp/x.yaml"}, out, err), 1);
  EXPECT_EQ(run_import({std::string(DRIFT_MAPS_DIR) + "/demo_cloud.pcd", "-o", "/tmp/x.yaml", "--resolution", "0"}, out, err), 1);
  EXPECT_EQ(run_import({std::string(DRIFT_MAPS_DIR) + "/demo_cloud.pcd", "-o", "/tmp/x.yaml", "--wall-band", "2,1"}, out, err), 1);
}

}  // namespace
}  // namespace drift::cli
