// Maps as tile directories (<id>.tiles) in drift serve: listed from their index, planned on
// as their ROS twin is, refused over the cell limit or with a tile missing, deleted whole.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <nlohmann/json.hpp>

#include "engine/grid/ros_map_io.hpp"
#include "engine/grid/tile_directory.hpp"
#include "tests/server/http/test_server.hpp"
#include "tests/support/bundled_files.hpp"
#include "tests/support/test_client.hpp"

namespace drift::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A maps folder with the bundled demo twice: as its ROS files (ros) and as tiles of 64
// cells (tiled). (demo, not a larger map: these run under the sanitizers too.)
struct TwinMaps : ScopedDir {
  TwinMaps() : ScopedDir("tiled_maps") {
    const OccupancyGrid demo = read_ros_map(kDemoYaml);
    write_ros_map(demo, (path() / "ros.yaml").string(), ".png");
    write_tile_directory(demo, (path() / "tiled.tiles").string(), 64);
  }
  std::string tiled() const { return (path() / "tiled.tiles").string(); }
};

json plan_on(std::uint16_t port, const std::string& map) {
  const json body = {{"map", map}, {"start", {4, 11.5}}, {"goal", {76, 31.5}},
                     {"options", {{"search", "hierarchical"}, {"smoothing", "off"}}}};
  return http_post_json(port, "/api/v1/plan", body).json();
}

TEST(TiledMap, IsListedAndPlansAsItsRosTwinDoes) {
  const TwinMaps maps;
  TestServer s([&](app::ServeConfig& c) { c.maps_dir = maps.path().string(); });
  const json ros = http_get(s.port(), "/api/v1/maps/ros").json();
  const json tiled = http_get(s.port(), "/api/v1/maps/tiled").json();
  for (const char* key : {"width", "height", "resolution", "cells"}) EXPECT_EQ(tiled[key], ros[key]) << key;
  const json a = plan_on(s.port(), "ros"), b = plan_on(s.port(), "tiled");
  ASSERT_EQ(a["status"], "found") << a.dump().substr(0, 300);
  EXPECT_EQ(b["status"], "found");
  EXPECT_EQ(b["cost"], a["cost"]);
  EXPECT_EQ(b["path"], a["path"]);
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/tiled/graph").json()["nodes"], http_get(s.port(), "/api/v1/maps/ros/graph").json()["nodes"]);
}

TEST(TiledMap, OverTheCellLimitItIsNotServedAndAnUploadIsRefused) {
  const TwinMaps maps;
  TestServer s([&](app::ServeConfig& c) {
    c.maps_dir = maps.path().string();
    c.max_cells = 300'000;  // demo is 320,000 cells
  });
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/tiled").status, 404);
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/ros").status, 404);
  const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=big&format=png&resolution=0.1", demo_png(), kBinary);
  EXPECT_EQ(up.status, 413) << up.body;
  EXPECT_NE(up.body.find("exceeds the limit of 300000 cells"), std::string::npos) << up.body;
}

TEST(TiledMap, WithATileMissingItIsNotServedOrItsPlanSaysWhichTile) {
  const TwinMaps maps;
  fs::path gone;
  for (const auto& e : fs::directory_iterator(maps.tiled())) {
    if (e.path().extension() == ".png") gone = e.path();
  }
  ASSERT_FALSE(gone.empty());
  {
    fs::rename(gone, gone.string() + ".away");
    TestServer s([&](app::ServeConfig& c) { c.maps_dir = maps.path().string(); });
    EXPECT_EQ(http_get(s.port(), "/api/v1/maps/tiled").status, 404) << "listed without a tile";
    EXPECT_EQ(http_get(s.port(), "/api/v1/maps/ros").status, 200);
    fs::rename(gone.string() + ".away", gone);
  }
  TestServer s([&](app::ServeConfig& c) { c.maps_dir = maps.path().string(); });
  ASSERT_EQ(http_get(s.port(), "/api/v1/maps/tiled").status, 200);
  fs::remove(gone);  // after listing, before the first plan reads the tiles
  const HttpReply r = http_post_json(s.port(), "/api/v1/plan", {{"map", "tiled"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}});
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(r.json()["error"]["code"], "map_unreadable");
  EXPECT_NE(r.body.find(gone.filename().string()), std::string::npos) << r.body;
  EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);
}

TEST(TiledMap, OneInTheDataDirIsDeletedWhole) {
  const TwinMaps maps;
  const ScopedDir data("tiled_data");
  fs::create_directories(data.path() / "maps");
  fs::copy(maps.tiled(), data.path() / "maps" / "mine.tiles");
  TestServer s({}, data.path());
  ASSERT_EQ(http_get(s.port(), "/api/v1/maps/mine").status, 200);
  EXPECT_EQ(http_request(s.port(), "DELETE", "/api/v1/maps/mine").status, 200);
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/mine").status, 404);
  for (const auto& e : fs::directory_iterator(data.path() / "maps")) ADD_FAILURE() << "left in maps/: " << e.path();
}


// An upload over the tiling size is read a row at a time into a tile directory: it lists and
// plans as the bundled map does, survives a restart, and a broken one leaves nothing.
TEST(TiledMap, AnUploadOverTheTilingSizeIsStoredAsTilesAndPlansAsTheBundledMap) {
  const ScopedDir data("tiled_data");
  const std::string png = demo_png();
  auto tiling = [](app::ServeConfig& c) { c.tile_maps_over_cells = 100'000; };  // demo: 320,000 cells
  {
    TestServer s(tiling, data.path());
    const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=up&format=png&resolution=0.1", png, kBinary);
    ASSERT_EQ(up.status, 201) << up.body;
    EXPECT_TRUE(fs::is_directory(data.path() / "maps" / "up.tiles"));
    EXPECT_EQ(up.json()["map"]["source"], "upload");
    EXPECT_EQ(up.json()["map"]["cells"], http_get(s.port(), "/api/v1/maps/demo").json()["cells"]);
    const json a = plan_on(s.port(), "demo"), b = plan_on(s.port(), "up");
    ASSERT_EQ(b["status"], "found") << b.dump().substr(0, 300);
    EXPECT_EQ(b["cost"], a["cost"]);
    const HttpReply broken = http_request(s.port(), "POST", "/api/v1/maps?name=broken&format=png&resolution=0.1",
                                          png.substr(0, png.size() / 2), kBinary);
    EXPECT_EQ(broken.status, 400) << broken.body;
    EXPECT_NE(broken.body.find("truncated or corrupt"), std::string::npos) << broken.body;
    EXPECT_EQ(http_get(s.port(), "/api/v1/maps/broken").status, 404);
  }
  TestServer s(tiling, data.path());  // a restart
  const json m = http_get(s.port(), "/api/v1/maps/up").json();
  EXPECT_EQ(m["source"], "upload");
  EXPECT_EQ(m["width"], 800);
  EXPECT_EQ(http_request(s.port(), "DELETE", "/api/v1/maps/up").status, 200);
  for (const auto& e : fs::directory_iterator(data.path() / "maps")) ADD_FAILURE() << "left in maps/: " << e.path();
  for (const auto& e : fs::directory_iterator(data.path() / "incoming")) ADD_FAILURE() << "left in incoming/: " << e.path();
}


// An imported map over the tiling size is stored as tiles too: the cells the import's
// report counts, and a route on it.
TEST(TiledMap, AnImportOverTheTilingSizeIsStoredAsTiles) {
  const ScopedDir data("tiled_data");
  TestServer s([&](app::ServeConfig& c) { c.tile_maps_over_cells = 100'000; }, data.path());
  const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=scanned&format=pcd", demo_cloud(), kBinary);
  ASSERT_EQ(up.status, 202) << up.body;
  const std::string job = up.json()["job"]["id"];
  json done;
  for (int i = 0; i < 1200; ++i) {
    done = http_get(s.port(), "/api/v1/jobs/" + job).json();
    if (done["state"] != "queued" && done["state"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(done["state"], "done") << done;
  EXPECT_TRUE(fs::is_directory(data.path() / "maps" / "scanned.tiles"));
  EXPECT_FALSE(fs::exists(data.path() / "maps" / "scanned.yaml"));
  const json map = http_get(s.port(), "/api/v1/maps/scanned").json();
  EXPECT_EQ(map["cells"]["free"], done["result"]["report"]["free_cells"]);
  EXPECT_EQ(map["source"], "cloud");
  const json plan = http_post_json(s.port(), "/api/v1/plan", {{"map", "scanned"}, {"start", {6, 11.5}}, {"goal", {74, 31.5}}}).json();
  EXPECT_EQ(plan["status"], "found") << plan.dump().substr(0, 300);
}

}  // namespace
}  // namespace drift::test
