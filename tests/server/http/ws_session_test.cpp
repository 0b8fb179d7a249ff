// WebSocket sessions over loopback: live plans and simulations, commands during a run,
// bad commands, and a client that stops reading.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "tests/server/http/test_server.hpp"
#include "tests/support/sanitizer_build.hpp"
#include "tests/support/test_client.hpp"

namespace drift::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

std::uint32_t u32_at(const std::string& s, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

TEST(WsSession, PlanStreamsSearchBatchesSmoothingAndTheResult) {
  TestServer s;
  WsClient ws(s.port());
  EXPECT_EQ(ws.read().type(), "hello");
  const json plan = {{"type", "plan"}, {"ref", "p1"}, {"map", "mine_a"}, {"start", {5, 15}}, {"goal", {150, 95}}};
  ws.send(plan);
  std::uint64_t opened = 0, closed = 0, batches = 0;
  std::set<std::string> phases;
  json started;
  const WsMessage result = ws.read_until("plan_result", [&](const WsMessage& m) {
    if (m.binary) {
      ASSERT_GE(m.data.size(), 20u);
      ASSERT_EQ(m.data.substr(0, 4), "DSB1");
      const std::uint32_t o = u32_at(m.data, 4), c = u32_at(m.data, 8);
      ASSERT_EQ(m.data.size(), 20u + 4u * (o + c));
      opened += o + u32_at(m.data, 12);
      closed += c + u32_at(m.data, 16);
      ++batches;
    } else if (m.type() == "smoothing") {
      phases.insert(m.json()["phase"].get<std::string>());
    } else if (m.type() == "plan_started") {
      started = m.json();
    } else if (m.type() == "error") {
      FAIL() << m.data;
    }
  });
  const json r = result.json();
  EXPECT_EQ(r["ref"], "p1");
  EXPECT_EQ(started["width"], 1600);
  EXPECT_GT(batches, 1u);
  // The cells streamed add up to the engine's own counters.
  EXPECT_EQ(opened, r["result"]["counters"]["opened"].get<std::uint64_t>());
  EXPECT_EQ(closed, r["result"]["counters"]["closed"].get<std::uint64_t>());
  EXPECT_EQ(phases, (std::set<std::string>{"raw", "candidate", "result"}));
  const WsMessage done = ws.read();
  EXPECT_EQ(done.type(), "done");
  EXPECT_EQ(done.json()["status"], "found");

  // The same route as REST gives.
  json body = plan;
  body.erase("type");
  body.erase("ref");
  const HttpReply rest = http_post_json(s.port(), "/api/v1/plan", body);
  EXPECT_EQ(rest.json()["path"], r["result"]["path"]);
  EXPECT_EQ(rest.json()["smoothed_path"], r["result"]["smoothed_path"]);
}

// Timings differ from one run to the next; everything else must not.
void drop_timings(json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      if (it.key().ends_with("time_ms")) it = j.erase(it);
      else drop_timings(*it++);
    }
  } else if (j.is_array()) {
    for (json& v : j) drop_timings(v);
  }
}

// REST and the WebSocket encode the same data with the same encoders (codec/points_json,
// sim_json): a plan's result, and a run's route and every frame, are the same values to the
// last digit either way.
TEST(WsSession, APlanAndARunCarryWhatRestGivesForTheSameRequest) {
  TestServer s;
  const json plan = {{"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}};
  const HttpReply rest_plan = http_post_json(s.port(), "/api/v1/plan", plan);
  ASSERT_EQ(rest_plan.status, 200) << rest_plan.body;
  WsClient ws(s.port());
  ASSERT_EQ(ws.read().type(), "hello");
  json command = plan;
  command["type"] = "plan";
  ws.send(command);
  json live = ws.read_until("plan_result", [](const WsMessage&) {}).json()["result"];
  json rest = rest_plan.json();
  drop_timings(live);
  drop_timings(rest);
  EXPECT_EQ(live, rest);
  ASSERT_FALSE(rest["smoothed_path"].empty());
  ws.read_until("done", [](const WsMessage&) {});

  const json run = {{"map", "demo"}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}};
  json with_frames = run;
  with_frames["frames"] = true;
  const HttpReply rest_run = http_post_json(s.port(), "/api/v1/simulate", with_frames);
  ASSERT_EQ(rest_run.status, 200) << rest_run.body.substr(0, 300);
  const json r = rest_run.json();
  command = run;
  command["type"] = "simulate";
  command["speed"] = 50;
  ws.send(command);
  // The route in use at the end: the run's first, or the last replanned one.
  json route = ws.read_until("simulation", [](const WsMessage&) {}).json()["path"];
  int compared = 0, version = 0;
  const WsMessage done = ws.read_until("done", [&](const WsMessage& m) {
    if (m.type() == "path") route = m.json()["path"];
    if (m.type() != "frame") return;
    json f = m.json();
    f.erase("type");
    version = f["path_version"].get<int>();
    const std::size_t step = f["step"].get<std::size_t>();
    ASSERT_LT(step, r["frames"].size());
    EXPECT_EQ(f, r["frames"][step]) << "step " << step;
    ++compared;
  });
  EXPECT_EQ(route, r["path"]);
  EXPECT_EQ(version, r["path_version"].get<int>());
  EXPECT_EQ(done.json()["metrics"], r["metrics"]);
  EXPECT_GT(compared, 100);
}

TEST(WsSession, SimulationStreamsFramesTakesObstaclesAndEndsDone) {
  TestServer s;
  WsClient ws(s.port());
  ws.read();  // hello
  ws.send({{"type", "simulate"}, {"map", "demo"}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}, {"speed", 20},
           {"candidates", true}});
  const json sim = ws.read_until("simulation", [](const WsMessage& m) { ASSERT_NE(m.type(), "error") << m.data; }).json();
  ASSERT_GT(sim["path"].size(), 10u);
  // Let a few frames pass, then put a walker on the route ahead of the robot.
  json frame;
  int frames = 0, last_step = -1;
  while (frames < 20) {
    const WsMessage m = ws.read();
    if (m.type() == "frame") {
      frame = m.json();
      EXPECT_GT(frame["step"].get<int>(), last_step);
      last_step = frame["step"].get<int>();
      ++frames;
    }
  }
  EXPECT_FALSE(frame["candidates"].empty());
  const json ahead = sim["path"][std::min<std::size_t>(sim["path"].size() - 1, 150)];
  ws.send({{"type", "add_obstacle"}, {"ref", "walker"},
           {"moving", {{"id", 77}, {"position", ahead}, {"radius", 0.3}, {"velocity", {-0.5, 0}}}}});
  bool acknowledged = false, seen_in_frame = false;
  json metrics;
  for (;;) {
    const WsMessage m = ws.read();
    const std::string type = m.type();
    ASSERT_NE(type, "error") << m.data;
    if (type == "obstacles") {
      EXPECT_EQ(m.json()["ref"], "walker");
      acknowledged = true;
    }
    if (type == "frame") {
      const json f = m.json();  // held: a range over a temporary's member would dangle
      for (const json& o : f["moving"]) seen_in_frame = seen_in_frame || o["id"] == 77;
      EXPECT_TRUE(!seen_in_frame || acknowledged);
    }
    if (type == "done") {
      metrics = m.json()["metrics"];
      break;
    }
  }
  EXPECT_TRUE(acknowledged);
  EXPECT_TRUE(seen_in_frame);
  EXPECT_EQ(metrics["status"], "reached") << metrics;
}

// The frames that arrive within `quiet` of one another, until a gap of `quiet`.
std::vector<int> frame_steps_until_quiet(WsClient& ws, std::chrono::milliseconds quiet) {
  std::vector<int> steps;
  while (const std::optional<WsMessage> m = ws.poll(quiet)) {
    if (m->type() == "frame") steps.push_back(m->json()["step"].get<int>());
  }
  return steps;
}

TEST(WsSession, StepAdvancesExactlyOneFrameWhilePaused) {
  TestServer s;
  WsClient ws(s.port());
  ws.read();
  ws.send({{"type", "simulate"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"speed", 1}});
  ws.read_until("simulation", [](const WsMessage&) {});
  // Running: a first frame, then the pause.
  int paused_at = ws.read_until("frame", [](const WsMessage&) {}).json()["step"].get<int>();
  ws.send({{"type", "pause"}});
  ws.read_until("ack", [&](const WsMessage& m) {
    if (m.type() == "frame") paused_at = m.json()["step"].get<int>();
  });
  // A frame computed as the pause landed may follow the ack; then nothing while paused
  // (frames come every 0.1 s at speed 1, so 0.6 s of quiet is six frames not sent).
  for (const int step : frame_steps_until_quiet(ws, std::chrono::milliseconds(600))) paused_at = step;
  for (const char* ref : {"s1", "s2"}) {
    ws.send({{"type", "step"}, {"ref", ref}});
    std::vector<int> steps;
    const WsMessage ack = ws.read_until("ack", [&](const WsMessage& m) {
      if (m.type() == "frame") steps.push_back(m.json()["step"].get<int>());
    });
    EXPECT_EQ(ack.json()["ref"], ref);
    for (const int step : frame_steps_until_quiet(ws, std::chrono::milliseconds(600))) steps.push_back(step);
    // Exactly one frame, the next one.
    ASSERT_EQ(steps, std::vector<int>{paused_at + 1}) << ref;
    paused_at = steps.front();
  }
  ws.send({{"type", "set_speed"}, {"speed", 50}});
  ws.send({{"type", "resume"}});
  const WsMessage done = ws.read_until("done", [](const WsMessage&) {});
  EXPECT_EQ(done.json()["job"], "simulate");
}

TEST(WsSession, BadCommandsGetErrorsAndTheSessionGoesOn) {
  TestServer s;
  WsClient ws(s.port());
  ws.read();
  auto error_of = [&](const std::string& text, bool binary = false) {
    ws.send_raw(text, binary);
    const WsMessage m = ws.read();
    EXPECT_EQ(m.type(), "error") << text << " -> " << m.data;
    return m.json()["error"]["code"].get<std::string>();
  };
  EXPECT_EQ(error_of(std::string(40, '[') + std::string(40, ']')), "too_large");
  EXPECT_EQ(error_of("{"), "invalid_format");
  EXPECT_EQ(error_of("[1,2]"), "invalid_argument");
  EXPECT_EQ(error_of(R"({"type":"fly"})"), "invalid_argument");
  EXPECT_EQ(error_of(R"({"type":"pause"})"), "conflict");
  EXPECT_EQ(error_of(R"({"type":"set_speed","speed":-1})"), "invalid_argument");
  EXPECT_EQ(error_of(R"({"type":"plan","map":"nope","start":[1,1],"goal":[2,2]})"), "not_found");
  EXPECT_EQ(error_of(R"({"type":"plan","map":"demo","start":[1,1]})"), "invalid_argument");
  EXPECT_EQ(error_of(R"({"type":"add_obstacle","static":{"circle":[1,1],"radius":1}})"), "conflict");
  EXPECT_EQ(error_of("\x01\x02", true), "invalid_format");
  // Still a working session.
  ws.send({{"type", "plan"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"options", {{"smoothing", "off"}}}});
  EXPECT_EQ(ws.read_until("done", [](const WsMessage&) {}).json()["status"], "found");
  // One job at a time.
  ws.send({{"type", "simulate"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"speed", 1}});
  ws.send({{"type", "plan"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}});
  const WsMessage busy = ws.read_until("error", [](const WsMessage&) {});
  EXPECT_EQ(busy.json()["error"]["code"], "busy");
  ws.send({{"type", "cancel"}});
  EXPECT_EQ(ws.read_until("done", [](const WsMessage&) {}).json()["status"], "cancelled");
}

TEST(WsSession, ForeignOriginIsRefused) {
  TestServer s;
  EXPECT_THROW(WsClient(s.port(), "/api/v1/ws", {{"Origin", "http://evil.example"}}), std::exception);
  EXPECT_NO_THROW(WsClient(s.port(), "/api/v1/ws", {{"Origin", "http://127.0.0.1:" + std::to_string(s.port())}}));
}

TEST(WsSession, AStalledReaderCostsBoundedMemoryAndOthersKeepTheirFrames) {
  TestServer s;
  const std::size_t before = resident_bytes();
  // A fast simulation with candidates to a client that never reads, behind a tiny buffer.
  WsClient stalled(s.port(), "/api/v1/ws", {}, 4096);
  stalled.send({{"type", "simulate"}, {"map", "mine_b"}, {"start", {4.05, 12.55, 0}}, {"goal", {195.95, 82.05}}, {"speed", 50},
                {"candidates", true}});
  // Meanwhile another session runs at 20 frames a second (five simulated seconds) and reads
  // everything: it gets every frame, in order, none merged away.
  const KeptUp reader = read_a_live_simulation(s.port());
  EXPECT_EQ(reader.gaps, 0);
  const std::size_t peak = reader.peak_rss;
  // The stalled one made the server merge its frames instead of queueing them.
  const std::string metrics = http_get(s.port(), "/metrics").body;
  const auto open = metrics.find("\ndrift_ws_sessions ");
  ASSERT_NE(open, std::string::npos);
  EXPECT_GE(std::stoi(metrics.substr(open + 19)), 1) << "the stalled session is still open";
  stalled.close();
  bool coalesced = false;
  for (int i = 0; i < 100 && !coalesced; ++i) {
    const std::string m = http_get(s.port(), "/metrics").body;
    const auto at = m.find("drift_ws_frames_coalesced_total ");
    coalesced = at != std::string::npos && m.substr(at + 33, 2) != "0\n";
    if (!coalesced) std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(coalesced);
  // Memory: the mine_b planning map (about 60 MB) plus bounded queues, not a backlog.
  EXPECT_LT(peak - std::min(peak, before), rss_allowance(std::size_t{200} << 20)) << "before " << before << " peak " << peak;
}

}  // namespace
}  // namespace drift::test
