// The REST routes over loopback with a real client: happy paths and errors.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "engine/core/engine_error.hpp"
#include "server/cli/commands.hpp"
#include "server/http/rest_api.hpp"
#include "tests/server/http/test_server.hpp"
#include "tests/support/bundled_files.hpp"
#include "tests/support/png_gray.hpp"
#include "tests/support/test_client.hpp"

namespace drift::test {
namespace {

using nlohmann::json;

const json kDemoPlan = {{"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}};

TEST(RestApi, HealthAndMaps) {
  TestServer s;
  const HttpReply h = http_get(s.port(), "/api/v1/health");
  ASSERT_EQ(h.status, 200);
  EXPECT_EQ(h.json()["status"], "ok");
  EXPECT_EQ(h.json()["maps"], 3);

  const json maps = http_get(s.port(), "/api/v1/maps").json()["maps"];
  ASSERT_EQ(maps.size(), 3u);
  EXPECT_EQ(maps[0]["id"], "demo");
  EXPECT_EQ(maps[0]["width"], 800);
  EXPECT_EQ(maps[0]["height"], 500);
  EXPECT_EQ(maps[0]["source"], "bundled");
  EXPECT_TRUE(maps[0]["read_only"].get<bool>());

  const HttpReply m = http_get(s.port(), "/api/v1/maps/mine_b");
  ASSERT_EQ(m.status, 200);
  EXPECT_DOUBLE_EQ(m.json()["resolution"].get<double>(), 0.1);
  EXPECT_EQ(m.json()["width"], 2000);

  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/nope").status, 404);
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/nope").json()["error"]["code"], "not_found");
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/..%2F..%2Fetc").status, 404);  // no such route
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/%2E%2E").status, 400);          // not a map id
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/" + std::string(100, 'a')).status, 400);
  EXPECT_EQ(http_request(s.port(), "DELETE", "/api/v1/maps/demo").status, 403);  // bundled
}

TEST(RestApi, ImageAndGrid) {
  TestServer s;
  const HttpReply png = http_get(s.port(), "/api/v1/maps/demo/image");
  ASSERT_EQ(png.status, 200);
  EXPECT_EQ(png.header("Content-Type"), "image/png");
  EXPECT_EQ(png.body.substr(1, 3), "PNG");

  const HttpReply yaml = http_get(s.port(), "/api/v1/maps/demo/grid");
  ASSERT_EQ(yaml.status, 200);
  EXPECT_NE(yaml.body.find("resolution: 0.1"), std::string::npos);
  EXPECT_NE(yaml.body.find("image: demo.png"), std::string::npos);

  const HttpReply bin = http_get(s.port(), "/api/v1/maps/demo/grid?format=binary");
  ASSERT_EQ(bin.status, 200);
  ASSERT_EQ(bin.body.size(), 40u + 800u * 500u);
  EXPECT_EQ(bin.body.substr(0, 4), "DGRD");
  std::size_t free_cells = 0;
  for (std::size_t i = 40; i < bin.body.size(); ++i) free_cells += bin.body[i] == 0;
  EXPECT_EQ(free_cells, http_get(s.port(), "/api/v1/maps/demo").json()["cells"]["free"].get<std::size_t>());
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/demo/grid?format=jpeg").status, 400);
  // The roadway width layer: a byte a free cell, the bundled roadways being 3-6 m wide.
  const HttpReply wid = http_get(s.port(), "/api/v1/maps/demo/grid?format=width");
  ASSERT_EQ(wid.status, 200);
  ASSERT_EQ(wid.body.size(), bin.body.size());
  EXPECT_EQ(wid.body.substr(0, 4), "DWID");
  std::size_t wide_cells = 0;
  for (std::size_t i = 40; i < wid.body.size(); ++i) {
    const auto w = static_cast<unsigned char>(wid.body[i]);
    EXPECT_EQ(w == 255, bin.body[i] != 0) << i;
    wide_cells += w != 255 && w * 0.05 > 2.5 && w * 0.05 < 7.0;
  }
  EXPECT_GT(wide_cells, free_cells * 9 / 10);
}

// The tiles of the finest level, decoded and put side by side, are the map's image; a tile
// asked again with its ETag is a 304; every bad z/x/y is a clear error.
TEST(RestApi, TilesAreTheMapImageInPiecesWithETags) {
  TestServer s;
  const json info = http_get(s.port(), "/api/v1/maps/mine_b").json();
  ASSERT_EQ(info["tiles"]["size"], 256);
  // mine_b is 2000 x 1200 cells: 2000 -> 1000 -> 500 -> 250 fits a tile, so four levels.
  ASSERT_EQ(info["width"], 2000);
  ASSERT_EQ(info["height"], 1200);
  ASSERT_EQ(info["tiles"]["levels"], 4);
  const HttpReply whole = http_get(s.port(), "/api/v1/maps/mine_b/image");
  ASSERT_EQ(whole.status, 200);
  const cv::Mat image = png_gray(whole.body);
  ASSERT_FALSE(image.empty());
  const int columns = (2000 + 255) / 256, rows = (1200 + 255) / 256;
  cv::Mat stitched(image.rows, image.cols, CV_8U, cv::Scalar(1));
  std::set<std::string> etags;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < columns; ++x) {
      const std::string target = "/api/v1/maps/mine_b/tiles/3/" + std::to_string(x) + "/" + std::to_string(y) + ".png";
      const HttpReply t = http_get(s.port(), target);
      ASSERT_EQ(t.status, 200) << target << ": " << t.body;
      EXPECT_EQ(t.header("Content-Type"), "image/png");
      const cv::Mat tile = png_gray(t.body);
      ASSERT_EQ(tile.type(), CV_8UC1);
      ASSERT_EQ(tile.cols, std::min(256, image.cols - x * 256)) << target;
      ASSERT_EQ(tile.rows, std::min(256, image.rows - y * 256)) << target;
      tile.copyTo(stitched(cv::Rect(x * 256, y * 256, tile.cols, tile.rows)));
      etags.insert(t.header("ETag"));
      // Asked again with its ETag: not modified, no body.
      const HttpReply again = http_get(s.port(), target, {{"If-None-Match", t.header("ETag")}});
      EXPECT_EQ(again.status, 304) << target;
      EXPECT_TRUE(again.body.empty());
    }
  }
  EXPECT_EQ(cv::countNonZero(stitched != image), 0);
  EXPECT_EQ(etags.size(), static_cast<std::size_t>(columns * rows));  // one ETag a tile
  // Level 0 is the whole map in one tile, halved three times.
  const HttpReply top = http_get(s.port(), "/api/v1/maps/mine_b/tiles/0/0/0.png");
  ASSERT_EQ(top.status, 200);
  const cv::Mat level0 = png_gray(top.body);
  EXPECT_EQ(level0.size(), cv::Size(250, 150));
  // Another map's tile at the same place has another ETag; a stale ETag gets the tile.
  const HttpReply other = http_get(s.port(), "/api/v1/maps/demo/tiles/0/0/0.png", {{"If-None-Match", top.header("ETag")}});
  EXPECT_EQ(other.status, 200);
  EXPECT_NE(other.header("ETag"), top.header("ETag"));

  const auto error = [&](const std::string& target) {
    const HttpReply r = http_get(s.port(), target);
    return std::to_string(r.status) + " " + (r.status >= 400 ? r.json()["error"]["message"].get<std::string>() : r.body.substr(0, 0));
  };
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/4/0/0.png"), "404 no tile 4/0/0: the map has levels 0-3");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/3/8/0.png"), "404 no tile 3/8/0: the map has levels 0-3, and level 3 has 8 x 5 tiles");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/3/0/5.png"), "404 no tile 3/0/5: the map has levels 0-3, and level 3 has 8 x 5 tiles");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/a/0/0.png"), "400 tile z, x and y must be whole numbers from 0, not 'a'");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/-1/0/0.png"), "400 tile z, x and y must be whole numbers from 0, not '-1'");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/0/0/1.5.png"), "400 tile z, x and y must be whole numbers from 0, not '1.5'");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/0/0/99999999999999999999.png").substr(0, 4), "400 ");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/0/0/.png"), "400 tile z, x and y must be whole numbers from 0, not ''");
  EXPECT_EQ(error("/api/v1/maps/mine_b/tiles/0/0/0.jpg"), "404 tiles are served as /api/v1/maps/{id}/tiles/{z}/{x}/{y}.png");
  EXPECT_EQ(error("/api/v1/maps/nope/tiles/0/0/0.png").substr(0, 4), "404 ");
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/mine_b/tiles/0/0").status, 404);  // no such route
}

TEST(RestApi, PlanMatchesTheCli) {
  TestServer s;
  const HttpReply r = http_post_json(s.port(), "/api/v1/plan", kDemoPlan);
  ASSERT_EQ(r.status, 200) << r.body;
  std::ostringstream out, err;
  ASSERT_EQ(cli::run_plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5"},
                          out, err),
            0);
  const json cli = json::parse(out.str());
  const json rest = r.json();
  EXPECT_EQ(rest["path"], cli["path"]);
  EXPECT_EQ(rest["smoothed_path"], cli["smoothed_path"]);
  EXPECT_EQ(rest["metrics"], cli["metrics"]);
  EXPECT_EQ(rest["counters"]["opened"], cli["counters"]["opened"]);
  EXPECT_EQ(rest["options"], cli["options"]);

  // Options travel: classic octile without smoothing.
  json classic = kDemoPlan;
  classic["options"] = {{"heuristic", "octile"}, {"width_term", "off"}, {"corner_rule", false}, {"smoothing", "off"}};
  std::ostringstream out2, err2;
  ASSERT_EQ(cli::run_plan({"--map", kDemoYaml, "--start", "4,11.5", "--goal", "76,31.5",
                           "--heuristic", "octile", "--width-term", "off", "--corner-rule", "off", "--smooth", "off"},
                          out2, err2),
            0);
  const json rc = http_post_json(s.port(), "/api/v1/plan", classic).json();
  EXPECT_EQ(rc["path"], json::parse(out2.str())["path"]);
  EXPECT_FALSE(rc.contains("smoothed_path"));
}

TEST(RestApi, PlanErrors) {
  TestServer s;
  auto code = [&](const HttpReply& r) { return r.json()["error"]["code"].get<std::string>(); };
  const HttpReply malformed = http_request(s.port(), "POST", "/api/v1/plan", "{\"map\": \"demo\",");
  EXPECT_EQ(malformed.status, 400);
  EXPECT_EQ(code(malformed), "invalid_format");

  json h = kDemoPlan;
  h["options"] = {{"heuristic", "dijkstra"}};
  const HttpReply bad_h = http_post_json(s.port(), "/api/v1/plan", h);
  EXPECT_EQ(bad_h.status, 400);
  EXPECT_NE(bad_h.body.find("options.heuristic"), std::string::npos);

  json wall = kDemoPlan;
  wall["start"] = {0.05, 0.05};
  const HttpReply in_wall = http_post_json(s.port(), "/api/v1/plan", wall);
  EXPECT_EQ(in_wall.status, 400);
  EXPECT_EQ(code(in_wall), "start_blocked");

  json outside = kDemoPlan;
  outside["goal"] = {500, 500};
  EXPECT_EQ(code(http_post_json(s.port(), "/api/v1/plan", outside)), "goal_outside_map");

  json budget = kDemoPlan;
  budget["options"] = {{"max_expansions", 10}};
  const HttpReply limited = http_post_json(s.port(), "/api/v1/plan", budget);
  EXPECT_EQ(limited.status, 422);
  EXPECT_EQ(code(limited), "limit_reached");
  budget["options"] = {{"max_expansions", 1LL << 40}};  // more than the server allows
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", budget).status, 400);

  json extra = kDemoPlan;
  extra["colour"] = "red";
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", extra).status, 400);
  json nan = kDemoPlan;
  EXPECT_EQ(http_request(s.port(), "POST", "/api/v1/plan", R"({"map":"demo","start":[NaN,1],"goal":[1,1]})").status, 400);
  nan["start"] = {1e300, 1};
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", nan).status, 400);
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", json::array({1, 2})).status, 400);

  // Too large and too deep.
  const HttpReply big = http_request(s.port(), "POST", "/api/v1/plan", std::string(3 << 20, ' '));
  EXPECT_EQ(big.status, 413);
  EXPECT_EQ(code(big), "too_large");
  const HttpReply deep = http_request(s.port(), "POST", "/api/v1/plan", std::string(100, '[') + std::string(100, ']'));
  EXPECT_EQ(deep.status, 413);

  EXPECT_EQ(http_get(s.port(), "/api/v1/plan").status, 405);
  EXPECT_EQ(http_get(s.port(), "/api/v1/plan").header("Allow"), "POST");
  EXPECT_EQ(http_get(s.port(), "/api/v1/nothing").status, 404);
  EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);  // still serving
}

TEST(RestApi, NoPathIs422) {
  TestServer s;
  // Upload a map of two rooms with a wall between them.
  std::string pgm = "P5\n40 20\n255\n";
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) pgm.push_back(static_cast<char>(x == 20 || x == 0 || y == 0 || x == 39 || y == 19 ? 0 : 254));
  }
  const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=two_rooms&format=pgm&resolution=0.5", pgm,
                                    kBinary);
  ASSERT_EQ(up.status, 201) << up.body;
  const HttpReply r = http_post_json(s.port(), "/api/v1/plan", {{"map", "two_rooms"}, {"start", {4, 5}}, {"goal", {16, 5}}});
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["error"]["code"], "no_path");
}

TEST(RestApi, Simulate) {
  TestServer s;
  json body = {{"map", "demo"}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}, {"frames", true}};
  const HttpReply r = http_post_json(s.port(), "/api/v1/simulate", body);
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = r.json();
  EXPECT_EQ(j["metrics"]["status"], "reached");
  // One frame a step, and the first frame is the start (step 0).
  EXPECT_EQ(j["frames"].size(), j["metrics"]["steps"].get<std::size_t>() + 1);
  EXPECT_EQ(j["frames"].back()["status"], "reached");
  body["obstacles"] = {{"static", {{{"circle", {20, 11.5}}, {"radius", -1}}}}};
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/simulate", body).status, 400);
  body.erase("obstacles");
  body["options"] = {{"mode", "fuzzy"}};
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/simulate", body).status, 400);
  body["options"] = {{"max_time", 100000}};
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/simulate", body).status, 400);
}

TEST(RestApi, AgentsWalkTheRoadwayAndEveryFrameCarriesThemAndTheSafetyLayer) {
  TestServer s;
  const json miner = {{"kind", "miner"}, {"route", {{19, 12.5}, {5, 11.5}}}, {"speed", 1.2}, {"behaviour", "non_reactive"}};
  const json vehicle = {{"kind", "vehicle"}, {"route", {{30, 5.4}, {21, 7.5}}}, {"speed", 2.0}, {"side", "left"}};
  json body = {{"map", "demo"},
               {"start", {4, 11.5, 0}},
               {"goal", {20, 11.5}},
               {"frames", true},
               {"obstacles", {{"agents", {miner, vehicle}}}}};
  const HttpReply r = http_post_json(s.port(), "/api/v1/simulate", body);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  const json j = r.json();
  EXPECT_EQ(j["metrics"]["collisions"]["at_fault"], 0) << j["metrics"].dump();
  EXPECT_TRUE(j["metrics"]["collisions"]["not_at_fault"].is_number_integer());
  const json& f = j["frames"][10];
  ASSERT_EQ(f["agents"].size(), 2u);
  EXPECT_EQ(f["agents"][0]["kind"], "miner");
  EXPECT_EQ(f["agents"][1]["kind"], "vehicle");
  for (const char* k : {"id", "x", "y", "theta"}) EXPECT_TRUE(f["agents"][0][k].is_number()) << k;
  EXPECT_TRUE(f["safety"]["action"].is_string());
  EXPECT_TRUE(f["safety"]["ttc"].is_number());
  // The miner walks at the robot: the layer sees it coming (a time to collision within its
  // 3 s horizon) at some point.
  bool seen = false;
  for (const json& fr : j["frames"]) seen = seen || fr["safety"]["action"] != "none" || fr["safety"]["ttc"].get<double>() < 3.0;
  EXPECT_TRUE(seen);
  // The layer's reach and its hold after a stop are options (off here).
  json options = body;
  options["options"] = {{"safety", {{"reach", 0.0}, {"resume_after", 0.0}, {"spread", 0.5}}}};
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/simulate", options).status, 200);
  // Through rock: a 400 that names the agent.
  body["obstacles"]["agents"][1]["route"] = {{30, 5.4}, {30, 45}};
  const HttpReply bad = http_post_json(s.port(), "/api/v1/simulate", body);
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.json()["error"]["message"].get<std::string>().find("agents[1]"), std::string::npos) << bad.body;
}

TEST(RestApi, DemonstrationsArePlacedOnTheRouteAndRunAsPlaced) {
  TestServer s;
  const json body = {{"map", "mine_b"}, {"start", {4.05, 12.55, 0}}, {"goal", {195.95, 82.05}}, {"kind", "miner"}};
  const HttpReply r = http_post_json(s.port(), "/api/v1/demonstration", body);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  const json placed = r.json();
  ASSERT_EQ(placed["obstacles"]["agents"].size(), 1u);
  const json& miner = placed["obstacles"]["agents"][0];
  EXPECT_EQ(miner["kind"], "miner");
  // It starts ahead on the route and walks back towards the robot, to a point 3 m or more
  // from the start.
  const json& end = miner["route"].back();
  EXPECT_GE(std::hypot(end[0].get<double>() - 4.05, end[1].get<double>() - 12.55), 3.0);
  EXPECT_GT(placed["route"].size(), 100u);
  // Placed as it is, it runs.
  json run = {{"map", "demo"}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}, {"kind", "vehicle"}};
  const json vehicle = http_post_json(s.port(), "/api/v1/demonstration", run).json();
  ASSERT_EQ(vehicle["obstacles"]["agents"].size(), 1u) << vehicle.dump().substr(0, 300);
  EXPECT_EQ(vehicle["obstacles"]["agents"][0]["kind"], "vehicle");
  run.erase("kind");
  run["obstacles"] = vehicle["obstacles"];
  const HttpReply sim = http_post_json(s.port(), "/api/v1/simulate", run);
  ASSERT_EQ(sim.status, 200) << sim.body.substr(0, 300);
  EXPECT_EQ(sim.json()["metrics"]["collisions"]["at_fault"], 0);
  // Bad kinds and starts are 400s.
  json bad = body;
  bad["kind"] = "dragon";
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/demonstration", bad).status, 400);
  bad["kind"] = "ore";
  bad["start"] = {0.5, 0.5, 0};
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/demonstration", bad).status, 400);
}

TEST(RestApi, TheChassisPlansDrivesAndIsCheckedWhereItStands) {
  TestServer s;
  // The clearance rule at a pose: in the roadway it fits; 0.35 m from a wall, facing along
  // it, the 0.6 m-wide body with its margin does not; without a heading, it lists where it fits.
  const json open = http_post_json(s.port(), "/api/v1/fits", {{"map", "demo"}, {"pose", {4, 11.5, 0}}}).json();
  EXPECT_TRUE(open["fits"].get<bool>());
  EXPECT_EQ(open["footprint"]["type"], "rectangle");
  const json tight = http_post_json(s.port(), "/api/v1/fits", {{"map", "demo"}, {"pose", {4, 9.75, 0}}}).json();
  EXPECT_FALSE(tight["fits"].get<bool>());
  EXPECT_LT(tight["gap_m"].get<double>(), 0.05);
  const json any = http_post_json(s.port(), "/api/v1/fits", {{"map", "demo"}, {"pose", {4, 11.5}}}).json();
  EXPECT_EQ(any["headings_rad"].size(), 16u);
  // The footprint changes the plan, and the answer names it.
  json disc = kDemoPlan;
  disc["robot"] = {{"footprint", {{"type", "circle"}, {"radius", 0.6}}}};
  const HttpReply a = http_post_json(s.port(), "/api/v1/plan", kDemoPlan), b = http_post_json(s.port(), "/api/v1/plan", disc);
  ASSERT_EQ(a.status, 200);
  ASSERT_EQ(b.status, 200);
  EXPECT_EQ(a.json()["footprint"]["type"], "rectangle");
  EXPECT_EQ(b.json()["footprint"]["type"], "circle");
  EXPECT_NE(a.json()["counters"]["opened"], b.json()["counters"]["opened"]);
  // A start with a heading facing away from the route: it says what the robot must do.
  json back = kDemoPlan;
  back["start"] = {4, 11.5, 3.14};
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", back).json()["start_manoeuvre"]["kind"], "turn_on_spot");
  // A simulation with reverse allowed and its chassis in the start message and result.
  json run = {{"map", "demo"},
              {"start", {4, 11.5, 3.14}},
              {"goal", {20, 11}},
              {"options", {{"robot", {{"v_min", -0.3}, {"footprint", {{"type", "rectangle"}, {"length", 0.9}, {"width", 0.5}}}}}}}};
  const HttpReply r = http_post_json(s.port(), "/api/v1/simulate", run);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["metrics"]["status"], "reached");
  // Bad chassis values are 400s naming the field.
  auto error_of = [&](const json& body, const char* route) {
    const HttpReply e = http_post_json(s.port(), route, body);
    EXPECT_EQ(e.status, 400) << e.body;
    return e.json()["error"]["message"].get<std::string>();
  };
  run["options"]["robot"] = {{"v_min", 0.5}, {"v_max", 0.4}};
  EXPECT_NE(error_of(run, "/api/v1/simulate").find("options.robot.v_min"), std::string::npos);  // above v_max
  run["options"]["robot"] = {{"slip", 0.9}};
  EXPECT_NE(error_of(run, "/api/v1/simulate").find("options.robot.slip"), std::string::npos);
  run["options"]["robot"] = {{"footprint", {{"type", "polygon"}, {"points", {{-1, -1}, {1, 1}, {1, -1}, {-1, 1}}}}}};
  EXPECT_NE(error_of(run, "/api/v1/simulate").find("options.robot.footprint: the polygon is self-intersecting"),
            std::string::npos);
  disc["robot"] = {{"footprint", {{"type", "rectangle"}, {"length", -1}, {"width", 0.6}}}};
  EXPECT_NE(error_of(disc, "/api/v1/plan").find("robot.footprint: length must be"), std::string::npos);
  disc["robot"] = {{"footprint", {{"type", "polygon"}, {"points", {{0, 0}, {1, 0}}}}}};
  EXPECT_NE(error_of(disc, "/api/v1/plan").find("at least 3 points"), std::string::npos);
}

TEST(RestApi, OpenApiListsEveryRouteAndEveryDocumentedRouteAnswers) {
  TestServer s;
  const HttpReply doc = http_get(s.port(), "/api/v1/openapi.json");
  ASSERT_EQ(doc.status, 200);
  const json paths = doc.json()["paths"];
  for (const http::RouteSpec& r : http::api_routes()) {
    std::string method = r.method;
    for (char& c : method) c = static_cast<char>(std::tolower(c));
    EXPECT_TRUE(paths.contains(r.pattern) && paths[r.pattern].contains(method)) << r.method << " " << r.pattern;
  }
  std::size_t documented = 0;
  for (const auto& [path, methods] : paths.items()) {
    for (const auto& [method, op] : methods.items()) {
      ++documented;
      std::string target = path;
      const auto brace = target.find("{id}");
      if (brace != std::string::npos) target.replace(brace, 4, path.find("/jobs/") != std::string::npos ? "job-999" : "nope");
      std::string upper = method;
      for (char& c : upper) c = static_cast<char>(std::toupper(c));
      const HttpReply r = http_request(s.port(), upper, target, upper == "POST" ? "{}" : "");
      // Answered by its route: never the router's "no route" or "method not allowed".
      EXPECT_NE(r.status, 405) << upper << " " << target;
      EXPECT_EQ(r.body.find("no route"), std::string::npos) << upper << " " << target << ": " << r.body;
      EXPECT_TRUE(op["responses"].contains(std::to_string(r.status)) || r.status == 400)
          << upper << " " << target << " answered " << r.status;
    }
  }
  EXPECT_EQ(documented, http::api_routes().size());
}

TEST(RestApi, TokenGuardsTheApi) {
  TestServer s([](app::ServeConfig& c) { c.token = "correct-horse-battery"; });
  const HttpReply none = http_get(s.port(), "/api/v1/health");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(none.json()["error"]["code"], "unauthorized");
  EXPECT_EQ(none.header("WWW-Authenticate"), "Bearer");
  EXPECT_EQ(http_get(s.port(), "/api/v1/health", {{"Authorization", "Bearer wrong-horse-battery"}}).status, 401);
  EXPECT_EQ(http_get(s.port(), "/api/v1/health", {{"Authorization", "Bearer correct-horse-battery"}}).status, 200);
  EXPECT_EQ(http_get(s.port(), "/metrics").status, 401);
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", kDemoPlan).status, 401);
  // The page itself loads, so it can ask for the token.
  EXPECT_EQ(http_get(s.port(), "/").status, 200);
  EXPECT_THROW(WsClient(s.port()), std::exception);
  EXPECT_NO_THROW(WsClient(s.port(), "/api/v1/ws?token=correct-horse-battery"));
}

TEST(RestApi, RefusesAnOpenBindWithoutAToken) {
  app::ServeConfig c;
  c.host = "0.0.0.0";
  EXPECT_THROW(http::HttpServer{c}, EngineError);
  try {
    http::HttpServer server(c);
  } catch (const EngineError& e) {
    EXPECT_NE(std::string(e.what()).find("token"), std::string::npos);
  }
}

TEST(RestApi, DrainingAnswersHealth503AndStillServesUntilTheListenerCloses) {
  TestServer s([](app::ServeConfig& c) { c.drain_delay_s = 2; });
  std::thread stopping([&] { s.stop(); });
  HttpReply health;
  for (int i = 0; i < 200; ++i) {  // the drain starts at once; poll until health says so
    health = http_get(s.port(), "/api/v1/health");
    if (health.status == 503) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(health.status, 503);
  EXPECT_EQ(json::parse(health.body)["status"], "draining");
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", kDemoPlan).status, 200);  // still served
  stopping.join();
  EXPECT_THROW(http_get(s.port(), "/api/v1/health"), std::exception);  // then the listener closes

  app::ServeConfig bad;
  bad.drain_delay_s = -1;
  EXPECT_THROW(bad.validate(), EngineError);
  bad.drain_delay_s = std::nan("");
  EXPECT_THROW(bad.validate(), EngineError);
}

TEST(RestApi, AHierarchicalPlanNamesTheRoadwaysOfTheGraphAndCostsWhatTheFlatOneDoes) {
  TestServer s;
  const json body = {{"map", "mine_b"}, {"start", {4.05, 12.55}}, {"goal", {195.95, 82.05}}};
  json hier = body, flat = body;
  hier["options"] = {{"search", "hierarchical"}, {"smoothing", "off"}};
  flat["options"] = {{"search", "flat"}, {"smoothing", "off"}};
  const json h = http_post_json(s.port(), "/api/v1/plan", hier).json();
  const json f = http_post_json(s.port(), "/api/v1/plan", flat).json();
  ASSERT_EQ(h["status"], "found") << h.dump().substr(0, 300);
  EXPECT_EQ(h["search_mode"], "hierarchical");
  EXPECT_EQ(f["search_mode"], "flat");
  EXPECT_EQ(h["corridor"]["full_search"], false);
  EXPECT_LT(h["counters"]["closed"].get<double>(), f["counters"]["closed"].get<double>());
  EXPECT_NEAR(h["cost"].get<double>(), f["cost"].get<double>(), 0.01 * f["cost"].get<double>());
  // The roadways are the graph's segments, and run about as far as the route.
  const json graph = http_get(s.port(), "/api/v1/maps/mine_b/graph").json();
  double along = 0;
  ASSERT_GT(h["roadways"].size(), 3u);
  for (const json& leg : h["roadways"]) {
    EXPECT_LT(leg["edge"].get<std::size_t>(), graph["edges"].get<std::size_t>());
    along += leg["length_m"].get<double>();
  }
  EXPECT_NEAR(along, h["length_m"].get<double>(), 0.25 * h["length_m"].get<double>());
  // mine_b (2.4 M cells) is below the size where "auto" goes hierarchical.
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", body).json()["search_mode"], "flat");
  json bad = body;
  bad["options"] = {{"search", "sideways"}};
  const HttpReply r = http_post_json(s.port(), "/api/v1/plan", bad);
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("options.search"), std::string::npos);
}

TEST(RestApi, StaticFiles) {
  TestServer s;
  const HttpReply index = http_get(s.port(), "/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.header("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(index.header("Cache-Control"), "no-cache");
  const HttpReply js = http_get(s.port(), "/js/app.js");
  EXPECT_EQ(js.header("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(http_get(s.port(), "/js/app.js", {{"If-None-Match", js.header("ETag")}}).status, 304);
  EXPECT_EQ(http_get(s.port(), "/../secret.txt").status, 404);
  EXPECT_EQ(http_get(s.port(), "/%2e%2e/secret.txt").status, 404);
  EXPECT_EQ(http_get(s.port(), "/js/%2e%2e/%2e%2e/secret.txt").status, 404);
  EXPECT_EQ(http_get(s.port(), "/.hidden").status, 404);
  EXPECT_EQ(http_get(s.port(), "/nothing.html").status, 404);
  EXPECT_EQ(http_get(s.port(), "/%zz").status, 400);
  EXPECT_EQ(http_request(s.port(), "POST", "/index.html", "x").status, 405);
}

TEST(RestApi, MetricsCountRequestsByRoute) {
  TestServer s;
  http_get(s.port(), "/api/v1/maps/demo");
  http_get(s.port(), "/api/v1/maps/nope");
  const HttpReply m = http_get(s.port(), "/metrics");
  ASSERT_EQ(m.status, 200);
  EXPECT_NE(m.body.find("drift_http_requests_total{route=\"/api/v1/maps/{id}\",method=\"GET\",status=\"200\"} 1"),
            std::string::npos)
      << m.body;
  EXPECT_NE(m.body.find("status=\"404\"} 1"), std::string::npos);
  EXPECT_NE(m.body.find("drift_http_request_duration_seconds_bucket{route=\"/api/v1/maps/{id}\",le=\"+Inf\"} 2"),
            std::string::npos);
  EXPECT_NE(m.body.find("drift_ws_sessions 0"), std::string::npos);
}

TEST(RestApi, MalformedHttpIsAnsweredAndTheServerGoesOn) {
  TestServer s;
  EXPECT_EQ(http_get(s.port(), "/api/v1/health", {{"X-Big", std::string(20000, 'a')}}).status, 431);
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps?name=a&name=b").status, 400);  // repeated parameter
  EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);
}

}  // namespace
}  // namespace drift::test
