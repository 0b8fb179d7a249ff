#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server/cli/commands.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift::cli {
namespace {

namespace fs = std::filesystem;

TEST(ExperimentsCommand, WritesTheReportAndShowsProgress) {
  const test::ScopedDir scoped("experiments");
  const fs::path dir = scoped.path() / "out";  // made by the command
  std::ostringstream out, err;
  ASSERT_EQ(run_experiments({"--maps", std::string(DRIFT_MAPS_DIR) + "/demo.yaml", "--pairs", "2", "--scenarios", "1",
                             "--out", dir.string()},
                            out, err),
            0)
      << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j.at("report").get<std::string>(), (dir / "report.md").string());
  EXPECT_TRUE(fs::exists(dir / "csv" / "dwa.csv"));
  EXPECT_TRUE(fs::exists(dir / "pictures" / "demo_width.png"));
  EXPECT_NE(err.str().find("experiments: 100 %"), std::string::npos) << err.str();  // not a terminal: lines
}

TEST(ExperimentsCommand, BadArgumentsAndMaps) {
  std::ostringstream out, err;
  EXPECT_EQ(run_experiments({"--pairs", "-1"}, out, err), 2);
  EXPECT_EQ(run_experiments({"--pairs", "many"}, out, err), 2);
  EXPECT_EQ(run_experiments({"--threads", "0"}, out, err), 2);
  EXPECT_EQ(run_experiments({"--maps", ","}, out, err), 2);
  EXPECT_EQ(run_experiments({"--seed", "-3"}, out, err), 2);
  EXPECT_EQ(run_experiments({"stray"}, out, err), 2);
  err.str("");
  EXPECT_EQ(run_experiments({"--maps", "/nonexistent/map.yaml", "--out", "/tmp/drift_never"}, out, err), 1);
  EXPECT_NE(err.str().find("\"error\""), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists("/tmp/drift_never"));  // nothing written for a run that failed
}

}  // namespace
}  // namespace drift::cli
