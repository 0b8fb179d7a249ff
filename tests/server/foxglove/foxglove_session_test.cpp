// The Foxglove socket (/api/v1/foxglove) over loopback: the subprotocol handshake, channels
// that come and go with the runs, bad client messages answered with status ops, a client
// that stops reading, and MCAP recordings over REST. The published client and reader check
// the same from outside in tests/foxglove/.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/core/engine_error.hpp"
#include "tests/server/http/test_server.hpp"
#include "tests/support/sanitizer_build.hpp"
#include "tests/support/test_client.hpp"

namespace drift::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

const Headers kSubprotocol = {{"Sec-WebSocket-Protocol", "foxglove.websocket.v1"}};

std::string op_of(const WsMessage& m) { return m.binary ? "binary" : m.json().value("op", ""); }

// Reads until a text op of this kind; binary and other ops are skipped (or handed to seen).
json read_op(WsClient& ws, const std::string& op, std::chrono::milliseconds timeout = 30s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    const WsMessage m = ws.read(left.count() > 0 ? left : 1ms);
    if (op_of(m) == op) return m.json();
  }
}

// The channels of one Drift session, by topic suffix.
std::map<std::string, std::uint32_t> session_channels(const json& advertise, const std::string& session) {
  std::map<std::string, std::uint32_t> out;
  const std::string prefix = "/session/" + session + "/";
  for (const json& c : advertise["channels"]) {
    const std::string topic = c["topic"];
    if (topic.starts_with(prefix)) out[topic.substr(prefix.size())] = c["id"];
  }
  return out;
}

// A Drift session holding a paused simulation on demo; its Foxglove session id.
std::string start_paused_simulation(WsClient& drift) {
  const json hello = drift.read().json();
  drift.send({{"type", "simulate"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"speed", 20}});
  drift.send({{"type", "pause"}});
  return hello["session"];
}

TEST(FoxgloveSession, NeedsItsSubprotocolAndOpensWithServerInfo) {
  TestServer s;
  EXPECT_THROW(WsClient(s.port(), "/api/v1/foxglove"), std::exception);
  const HttpReply plain = http_get(s.port(), "/api/v1/foxglove");
  EXPECT_EQ(plain.status, 426);
  WsClient fox(s.port(), "/api/v1/foxglove", kSubprotocol);
  const json info = fox.read().json();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "drift");
  EXPECT_TRUE(info["capabilities"].is_array());
}

TEST(FoxgloveSession, TheSameTokenAndOriginRulesAsDriftsSocket) {
  TestServer s([](app::ServeConfig& c) { c.token = "s3cret-token"; });
  EXPECT_THROW(WsClient(s.port(), "/api/v1/foxglove", kSubprotocol), std::exception);
  Headers foreign = kSubprotocol;
  foreign.emplace_back("Authorization", "Bearer s3cret-token");
  foreign.emplace_back("Origin", "http://evil.example");
  EXPECT_THROW(WsClient(s.port(), "/api/v1/foxglove", foreign), std::exception);
  EXPECT_NO_THROW(WsClient(s.port(), "/api/v1/foxglove?token=s3cret-token", kSubprotocol));
}

TEST(FoxgloveSession, AnAllowedOriginMayConnectAndNoOther) {
  TestServer s([](app::ServeConfig& c) { c.allowed_origins = {"https://app.foxglove.dev"}; });
  Headers web = kSubprotocol;
  web.emplace_back("Origin", "https://app.foxglove.dev");
  EXPECT_NO_THROW(WsClient(s.port(), "/api/v1/foxglove", web));
  Headers other = kSubprotocol;
  other.emplace_back("Origin", "https://app.foxglove.dev.evil.example");
  EXPECT_THROW(WsClient(s.port(), "/api/v1/foxglove", other), std::exception);
  app::ServeConfig bad;
  for (const char* o : {"app.foxglove.dev", "https://app.foxglove.dev/", "https://", "ftp://x"}) {
    bad.allowed_origins = {o};
    EXPECT_THROW(bad.validate(), EngineError) << o;
  }
}

TEST(FoxgloveSession, ARunsChannelsAreAdvertisedWhileItLivesAndUnadvertisedWhenItEnds) {
  TestServer s;
  WsClient fox(s.port(), "/api/v1/foxglove", kSubprotocol);
  EXPECT_EQ(op_of(fox.read()), "serverInfo");
  WsClient drift(s.port());
  const std::string session = start_paused_simulation(drift);
  const json advertised = read_op(fox, "advertise");
  const auto channels = session_channels(advertised, session);
  for (const char* t : {"map", "map/width", "route/smoothed", "robot", "robot/footprint", "agents", "dwa/candidates",
                        "dwa/chosen", "state", "log"}) {
    EXPECT_TRUE(channels.contains(t)) << t;
  }
  for (const json& c : advertised["channels"]) {
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_TRUE(json::accept(c["schema"].get<std::string>()));
  }
  // A client that connects while the run lives is told of it at once.
  WsClient late(s.port(), "/api/v1/foxglove", kSubprotocol);
  EXPECT_EQ(op_of(late.read()), "serverInfo");
  EXPECT_EQ(session_channels(read_op(late, "advertise"), session), channels);
  json subscribe = {{"op", "subscribe"}, {"subscriptions", json::array()}};
  subscribe["subscriptions"].push_back({{"id", 7}, {"channelId", channels.at("state")}});
  late.send(subscribe);
  drift.send({{"type", "resume"}});
  // Message data: opcode 1, the subscription id, the time stamp, the JSON payload.
  WsMessage data;
  for (data = late.read(); !data.binary; data = late.read()) {
  }
  ASSERT_GE(data.data.size(), 13u);
  EXPECT_EQ(data.data[0], '\x01');
  std::uint32_t sub;
  std::uint64_t stamp;
  std::memcpy(&sub, data.data.data() + 1, 4);
  std::memcpy(&stamp, data.data.data() + 5, 8);
  EXPECT_EQ(sub, 7u);
  const json state = json::parse(data.data.substr(13));
  EXPECT_EQ(stamp, static_cast<std::uint64_t>(std::llround(state["t"].get<double>() * 1e9)));
  drift.read_until("done", [](const WsMessage&) {}, 60s);
  for (WsClient* c : {&fox, &late}) {
    const json gone = read_op(*c, "unadvertise");
    std::vector<std::uint32_t> ids = gone["channelIds"];
    EXPECT_EQ(ids.size(), channels.size());
    for (const auto& [topic, id] : channels) EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << topic;
  }
}

TEST(FoxgloveSession, BadClientMessagesGetAStatusAndTheSessionCarriesOn) {
  TestServer s;
  WsClient fox(s.port(), "/api/v1/foxglove", kSubprotocol);
  EXPECT_EQ(op_of(fox.read()), "serverInfo");
  WsClient drift(s.port());
  const std::string session = start_paused_simulation(drift);
  const auto channels = session_channels(read_op(fox, "advertise"), session);
  auto expect_error = [&](const std::string& sent, bool binary, const std::string& says) {
    SCOPED_TRACE(sent.substr(0, 60));
    fox.send_raw(sent, binary);
    const json status = read_op(fox, "status", 10s);
    EXPECT_EQ(status["level"], 2) << sent.substr(0, 80);
    EXPECT_NE(status["message"].get<std::string>().find(says), std::string::npos) << status.dump();
  };
  expect_error("{\"op\": \"frobnicate\"}", false, "unknown op 'frobnicate'");
  expect_error("not json {", false, "not a JSON op");
  expect_error("[1, 2]", false, "a JSON object with a string \"op\"");
  expect_error("{\"op\": \"subscribe\", \"subscriptions\": [{\"id\": 1, \"channelId\": 999999}]}", false, "no channel 999999");
  expect_error("{\"op\": \"subscribe\", \"subscriptions\": [{\"id\": -1, \"channelId\": 1}]}", false, "uint32");
  expect_error("{\"op\": \"subscribe\", \"subscriptions\": 5}", false, "must be an array");
  expect_error("{\"op\": \"unsubscribe\", \"subscriptionIds\": [42]}", false, "no subscription 42");
  expect_error("{\"op\": \"getParameters\", \"parameterNames\": []}", false, "capability");
  expect_error(std::string("\x02\x00\x00\x00\x00", 5), true, "no binary messages");
  // Two subscriptions under one id: the first holds, the second is refused.
  json twice = {{"op", "subscribe"}, {"subscriptions", json::array()}};
  twice["subscriptions"].push_back({{"id", 3}, {"channelId", channels.at("state")}});
  twice["subscriptions"].push_back({{"id", 3}, {"channelId", channels.at("robot")}});
  expect_error(twice.dump(), false, "subscription id 3 is already in use");
  // Still serving: the first subscription gets the state.
  drift.send({{"type", "step"}});
  WsMessage data;
  for (data = fox.read(); !data.binary; data = fox.read()) {
  }
  std::uint32_t sub;
  std::memcpy(&sub, data.data.data() + 1, 4);
  EXPECT_EQ(sub, 3u);
  EXPECT_TRUE(json::parse(data.data.substr(13)).contains("safety"));
  // A message over the 1 MiB limit ends that session (close code 1009), and only that one.
  bool closed = false;
  try {
    fox.send_raw("{\"op\": \"subscribe\", \"x\": \"" + std::string(2 << 20, 'a') + "\"}");
    for (;;) fox.read(10s);
  } catch (const std::exception&) {
    closed = true;
  }
  EXPECT_TRUE(closed);
  drift.send({{"type", "cancel"}});
  json ack;
  do ack = drift.read_until("ack", [](const WsMessage&) {}).json();
  while (ack["command"] != "cancel");  // the Drift session is alive and answers
  // The server is still up for everyone else.
  EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);
}

TEST(FoxgloveSession, AClientThatNeverReadsCostsBoundedMemoryAndSlowsNobody) {
  TestServer s;
  const std::size_t before = resident_bytes();
  WsClient stalled(s.port(), "/api/v1/foxglove", kSubprotocol, 4096);
  EXPECT_EQ(op_of(stalled.read()), "serverInfo");
  // mine_b at speed 50 with every channel subscribed, then the client stops reading.
  WsClient fast(s.port());
  const std::string session = fast.read().json()["session"];
  fast.send({{"type", "simulate"}, {"map", "mine_b"}, {"start", {4.05, 12.55, 0}}, {"goal", {195.95, 82.05}}, {"speed", 50}});
  const auto channels = session_channels(read_op(stalled, "advertise"), session);
  json subscribe = {{"op", "subscribe"}, {"subscriptions", json::array()}};
  std::uint32_t n = 0;
  for (const auto& [topic, id] : channels) subscribe["subscriptions"].push_back({{"id", n++}, {"channelId", id}});
  stalled.send(subscribe);
  // Meanwhile another session at 20 frames a second reads everything.
  const KeptUp reader = read_a_live_simulation(s.port());
  EXPECT_EQ(reader.gaps, 0);
  const std::size_t peak = reader.peak_rss;
  // The stalled client loses messages instead of holding them (on a slow machine, or under
  // the sanitizers, its queue may fill only after the reader is done: wait for it).
  const std::string sample = "\ndrift_foxglove_messages_dropped_total ";
  std::string metrics;
  std::size_t at = std::string::npos;
  std::uint64_t dropped = 0;
  for (const auto deadline = std::chrono::steady_clock::now() + 60s; dropped == 0 && std::chrono::steady_clock::now() < deadline;) {
    metrics = http_get(s.port(), "/metrics").body;
    at = metrics.find(sample);
    ASSERT_NE(at, std::string::npos);
    dropped = std::stoull(metrics.substr(at + sample.size()));
    if (dropped == 0) std::this_thread::sleep_for(100ms);
  }
  EXPECT_GT(dropped, 0u) << metrics.substr(at, 60);
  // The mine_b planning map (about 60 MB) plus bounded queues, not a backlog.
  EXPECT_LT(peak - std::min(peak, before), rss_allowance(std::size_t{250} << 20)) << "before " << before << " peak " << peak;
}

TEST(FoxgloveSession, ASimulationRecordedOverRestIsServedAsMcap) {
  TestServer s;
  const json body = {{"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"record", "mcap"}};
  const HttpReply r = http_post_json(s.port(), "/api/v1/simulate", body);
  ASSERT_EQ(r.status, 200) << r.body;
  const std::string id = r.json()["run"];
  EXPECT_EQ(r.json()["mcap"], "/api/v1/runs/" + id + ".mcap");
  const HttpReply file = http_get(s.port(), "/api/v1/runs/" + id + ".mcap");
  ASSERT_EQ(file.status, 200);
  EXPECT_EQ(file.body.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_EQ(file.body.substr(file.body.size() - 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_EQ(http_get(s.port(), "/api/v1/runs/0123456789abcdef.mcap").status, 404);
  EXPECT_EQ(http_get(s.port(), "/api/v1/runs/" + id).status, 404);
  EXPECT_EQ(http_get(s.port(), "/api/v1/runs/..%2f..%2fetc.mcap").status, 404);
  json bad = body;
  bad["record"] = "rosbag";
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/simulate", bad).status, 400);
}

}  // namespace
}  // namespace drift::test
