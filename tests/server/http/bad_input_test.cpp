// The bad-input matrix over a live server: every REST route and every WebSocket command
// gets malformed JSON, wrong types, missing and extra fields, huge numbers, NaN, negative
// sizes, unknown enum strings, invalid UTF-8, oversize bodies and path traversal; the
// sockets get slow-loris headers and half-closes. Each case must get a 4xx with a JSON
// error (an error message on the socket), the server must keep serving, and running the
// whole matrix again must not grow its memory.
#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/server/http/test_server.hpp"
#include "tests/support/test_client.hpp"

#include "tests/support/sanitizer_build.hpp"

namespace drift::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

const json kPlan = {{"map", "demo"},
                    {"start", {4, 11.5}},
                    {"goal", {76, 31.5}},
                    {"options",
                     {{"heuristic", "octile"}, {"corner_rule", true}, {"width_term", "g"}, {"lambda", 2},
                      {"smoothing", "off"}, {"max_deviation", 0.5}, {"max_expansions", 100000}, {"max_time_ms", 2000}}},
                    {"robot", {{"footprint", {{"type", "rectangle"}, {"length", 1.0}, {"width", 0.6}}}, {"margin", 0.05}}}};
const json kFits = {{"map", "demo"},
                    {"pose", {4, 11.5, 0}},
                    {"robot",
                     {{"footprint", {{"type", "rectangle"}, {"length", 1.0}, {"width", 0.6}, {"offset", 0.0}}},
                      {"margin", 0.05}, {"v_min", -0.3}, {"v_max", 1.0}, {"slip", 1.5}, {"plant_slip", 1.5}}}};
const json kSimulate = {
    {"map", "demo"},
    {"start", {4, 11.5, 0}},
    {"goal", {20, 11.5}},
    {"obstacles",
     {{"static", {{{"circle", {30, 11.5}}, {"radius", 0.5}}}},
      {"moving", {{{"position", {50, 11.5}}, {"radius", 0.3}, {"velocity", {-0.5, 0}}}}},
      {"agents",
       {{{"kind", "miner"}, {"route", {{18, 11.2}, {6, 11.5}}}, {"speed", 1.2}, {"behaviour", "yielding"}, {"side", "right"}}}}}},
    {"options",
     {{"mode", "improved"},
      {"predict", true},
      {"max_time", 5},
      {"robot", {{"footprint", {{"type", "circle"}, {"radius", 0.5}}}, {"v_min", -0.3}, {"slip", 1.5}}}}},
    {"frames", false},
    {"candidates", false}};

struct Case {
  std::string label, body;
};

// Values of every wrong type, and the numbers a decoder must refuse where it wants a
// sensible one; as JSON text, so NaN and overflowing literals can be among them.
const std::vector<std::string> kWrongValues = {"1", "-1", "\"x\"", "[]", "{}", "null", "true", "[1,\"a\"]", "1e308",
                                              "-1e308", "18446744073709551616", "\"\\ud800\""};

std::string with_value(json body, const std::vector<std::string>& path, const std::string& marker) {
  json* at = &body;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) at = &(*at)[path[i]];
  (*at)[path.back()] = marker;
  return body.dump();
}
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

// The JSON body matrix of one route from its valid body. enums: paths to string fields and
// a value they must refuse; sizes: paths to numbers that must not be negative.
std::vector<Case> body_matrix(const json& valid, const std::vector<std::vector<std::string>>& required,
                              const std::vector<std::pair<std::vector<std::string>, std::string>>& enums,
                              const std::vector<std::vector<std::string>>& sizes) {
  std::vector<Case> out;
  for (const char* m : {"{", "{\"map\":", "[1,2", "nul", "", "\"text\"", "123", "{\"map\":\"demo\"}}", "{'map':'demo'}"})
    out.push_back({std::string("malformed ") + m, m});
  const std::string text = valid.dump();
  const auto holds = [&](const char* s) { return text.find(s) != std::string::npos; };
  // The first number in the body becomes a literal JSON has no place for.
  const std::size_t num = text.find_first_of("0123456789"), num_end = text.find_first_not_of("0123456789.", num);
  for (const char* lit : {"NaN", "Infinity", "-Infinity", "1e999", "0x10"})
    if (num != std::string::npos) out.push_back({std::string("literal ") + lit, text.substr(0, num) + lit + text.substr(num_end)});
  if (holds("\"demo\"")) out.push_back({"invalid UTF-8 in a string", replaced(text, "\"demo\"", "\"de\xff\xfemo\"")});
  if (holds("\"map\"")) out.push_back({"invalid UTF-8 as a key", replaced(text, "\"map\"", "\"m\xc3\x28p\"")});
  out.push_back({"not an object", "[" + text + "]"});
  out.push_back({"extra field", replaced(text, "{", "{\"colour\":\"red\",")});
  // Every field and option: each wrong value.
  std::vector<std::vector<std::string>> fields;
  for (const auto& [k, v] : valid.items()) {
    fields.push_back({k});
    if (v.is_object())
      for (const auto& [k2, v2] : v.items()) fields.push_back({k, k2});
  }
  for (const auto& f : fields) {
    const json* at = &valid;
    for (const auto& k : f) at = &(*at)[k];
    for (const std::string& w : kWrongValues) {
      // Skip the few that are right for the field: 1 for a number, true for a flag, and an
      // empty object where everything in it is optional.
      if ((w == "1" && at->is_number()) || (w == "true" && at->is_boolean()) ||
          (w == "{}" && (f.back() == "options" || f.back() == "obstacles" || f.back() == "robot")) ||
          (w == "-1" && f.back() == "v_min") ||
          (w == "[]" && (f.back() == "static" || f.back() == "moving" || f.back() == "agents")))
        continue;
      const std::string label = "wrong value " + w + " at " + f.back();
      out.push_back({label, replaced(with_value(valid, f, "@@@"), "\"@@@\"", w)});
    }
    if (f.size() == 2 && f[0] == "options") out.push_back({"extra option at " + f[1], replaced(text, "\"options\":{", "\"options\":{\"bogus\":1,")});
  }
  for (const auto& r : required) {
    json b = valid;
    json* at = &b;
    for (std::size_t i = 0; i + 1 < r.size(); ++i) at = &(*at)[r[i]];
    at->erase(r.back());
    out.push_back({"missing " + r.back(), b.dump()});
  }
  for (const auto& [path, value] : enums) out.push_back({"unknown " + path.back() + " " + value, with_value(valid, path, value)});
  for (const auto& path : sizes) {
    out.push_back({"negative " + path.back(), replaced(with_value(valid, path, "@@@"), "\"@@@\"", "-1")});
    out.push_back({"huge " + path.back(), replaced(with_value(valid, path, "@@@"), "\"@@@\"", "1e300")});
  }
  out.push_back({"too deep", std::string(100, '[') + std::string(100, ']')});
  out.push_back({"oversize body", "{\"map\":\"" + std::string(2 << 20, 'a') + "\"}"});
  return out;
}

// Chassis values no robot has, each naming its field.
void add_bad_chassis(std::vector<Case>& out, const json& valid, const std::vector<std::string>& robot) {
  auto with = [&](const char* label, const char* key, const json& value) {
    json b = valid;
    json* at = &b;
    for (const auto& k : robot) at = &(*at)[k];
    (*at)[key] = value;
    out.push_back({label, b.dump()});
  };
  auto polygon = [](const json& points) { return json{{"type", "polygon"}, {"points", points}}; };
  with("v_min above v_max", "v_min", 1.5);
  with("slip below 1", "slip", 0.9);
  with("plant slip below 1", "plant_slip", 0.5);
  with("two-point footprint", "footprint", polygon(json::parse("[[0, 0], [1, 0]]")));
  with("non-convex footprint", "footprint", polygon(json::parse("[[-1, -1], [1, 0], [-1, 1], [-0.5, 0]]")));
  with("self-intersecting footprint", "footprint", polygon(json::parse("[[-1, -1], [1, 1], [1, -1], [-1, 1]]")));
  with("zero-area footprint", "footprint", polygon(json::parse("[[-1, 0], [0, 0], [1, 0]]")));
  with("rotation centre outside", "footprint", polygon(json::parse("[[1, 1], [2, 1], [2, 2]]")));
  with("negative length", "footprint", json::parse(R"({"type": "rectangle", "length": -1, "width": 0.6})"));
  with("footprint without a type", "footprint", json::parse(R"({"length": 1, "width": 0.6})"));
  with("unknown footprint type", "footprint", json::parse(R"({"type": "blob"})"));
}

// Agents no roadway has: each error names the agent's index.
void add_bad_agents(std::vector<Case>& out, const json& valid) {
  auto with = [&](const char* label, const char* key, const json& value) {
    json b = valid;
    b["obstacles"]["agents"][0][key] = value;
    out.push_back({label, b.dump()});
  };
  with("agent route through rock", "route", json::parse("[[18, 11.2], [18, 40]]"));
  with("agent waypoint in rock", "route", json::parse("[[18, 11.2], [40, 3]]"));
  with("agent route of one point", "route", json::parse("[[18, 11.2]]"));
  with("agent kind unknown", "kind", "dragon");
  with("agent behaviour unknown", "behaviour", "aggressive");
  with("agent side unknown", "side", "middle");
  with("agent speed 0", "speed", 0);
  with("agent speed negative", "speed", -1.2);
  with("agent speed NaN as text", "speed", "NaN");
  with("agent speed too fast for a miner", "speed", 9);
  with("agent start time negative", "start_time", -1);
  with("agent radius huge", "radius", 50);
  json many = valid;
  for (int i = 0; i < 300; ++i) many["obstacles"]["agents"].push_back(valid["obstacles"]["agents"][0]);
  out.push_back({"more agents than the limit", many.dump()});
}

std::vector<Case> plan_cases() {
  auto out = body_matrix(kPlan, {{"map"}, {"start"}, {"goal"}},
                         {{{"options", "heuristic"}, "dijkstra"}, {{"options", "width_term"}, "maybe"},
                          {{"options", "smoothing"}, "sometimes"}, {{"map"}, "../../etc/passwd"},
                          {{"robot", "footprint", "type"}, "triangle"}},
                         {{"options", "lambda"}, {"options", "max_expansions"}, {"options", "max_time_ms"},
                          {"options", "max_deviation"}, {"robot", "margin"}});
  add_bad_chassis(out, kPlan, {"robot"});
  return out;
}
std::vector<Case> simulate_cases() {
  auto out = body_matrix(kSimulate, {{"map"}, {"start"}, {"goal"}},
                         {{{"options", "mode"}, "fast"}, {{"map"}, "..%2Fsecret"}}, {{"options", "max_time"}});
  add_bad_chassis(out, kSimulate, {"options", "robot"});
  add_bad_agents(out, kSimulate);
  // The safety layer's options, below the two levels the matrix walks.
  for (const char* key : {"stop_margin", "spread", "reach", "resume_after"}) {
    for (const char* w : {"-1", "99", "\"x\"", "null", "[]"}) {
      json body = kSimulate;
      body["options"]["safety"][key] = "@@@";
      out.push_back({std::string("safety ") + key + " " + w, replaced(body.dump(), "\"@@@\"", w)});
    }
  }
  return out;
}
const json kDemonstration = {{"map", "demo"}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}, {"kind", "miner"},
                              {"robot", {{"footprint", {{"type", "rectangle"}, {"length", 1.0}, {"width", 0.6}}}}}};
std::vector<Case> demonstration_cases() {
  auto out = body_matrix(kDemonstration, {{"map"}, {"start"}, {"goal"}, {"kind"}},
                         {{{"kind"}, "earthquake"}, {{"map"}, "../x"}, {{"robot", "footprint", "type"}, "blob"}},
                         {{"robot", "margin"}});
  add_bad_chassis(out, kDemonstration, {"robot"});
  return out;
}
std::vector<Case> fits_cases() {
  auto out = body_matrix(kFits, {{"map"}, {"pose"}}, {{{"robot", "footprint", "type"}, "square"}, {{"map"}, "../x"}},
                         {{"robot", "margin"}});
  add_bad_chassis(out, kFits, {"robot"});
  return out;
}

// Expects a 4xx with a JSON error; returns the number of cases.
int expect_rejected(std::uint16_t port, const std::string& method, const std::string& target, const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    HttpReply r;
    try {
      r = http_request(port, method, target, c.body, {{"Content-Type", "application/json"}});
    } catch (const std::exception& e) {
      // Past the body limit the server answers 413 and closes; a client still sending may
      // see the close (a broken pipe) before the answer. Anything else must be answered.
      if (c.body.size() <= (1u << 20)) ADD_FAILURE() << target << " " << c.label << ": no answer (" << e.what() << ")";
      continue;
    }
    EXPECT_TRUE(r.status >= 400 && r.status < 500) << target << " " << c.label << " -> " << r.status << " " << r.body.substr(0, 200);
    json j;
    EXPECT_NO_THROW(j = r.json()) << c.label;
    EXPECT_TRUE(j.contains("error") && j["error"]["code"].is_string() && j["error"]["message"].is_string())
        << c.label << " " << r.body.substr(0, 200);
  }
  return static_cast<int>(cases.size());
}

struct TargetCase {
  std::string method, target, body;
};

// Ids, paths and query strings that must be refused without touching anything outside.
std::vector<TargetCase> target_cases() {
  const std::string png = "\x89PNG\r\n\x1a\nnot really";
  std::vector<TargetCase> v = {
      {"GET", "/api/v1/maps/..%2F..%2Fetc%2Fpasswd", ""},
      {"GET", "/api/v1/maps/%2e%2e", ""},
      {"GET", "/api/v1/maps/demo%00", ""},
      {"GET", "/api/v1/maps/" + std::string(65, 'a'), ""},
      {"GET", "/api/v1/maps/de%ffmo", ""},
      {"GET", "/api/v1/maps/demo/image/..", ""},
      {"GET", "/api/v1/maps/..%2Fdemo/grid", ""},
      {"GET", "/api/v1/maps/demo/grid?format=%zz", ""},
      {"GET", "/api/v1/maps/demo/grid?format=", ""},
      {"GET", "/api/v1/maps/demo/grid?format=binary&format=yaml", ""},
      {"GET", "/api/v1/maps/demo/grid?format=../../x", ""},
      {"GET", "/api/v1/maps?" + std::string(5000, 'q'), ""},
      {"GET", "/api/v1/jobs/..%2F..%2Fx", ""},
      {"GET", "/api/v1/jobs/job-99999999999999999999", ""},
      {"DELETE", "/api/v1/jobs/%00", ""},
      {"DELETE", "/api/v1/maps/..%2Fmaps%2Fdemo", ""},
      {"DELETE", "/api/v1/maps/demo", ""},  // bundled: read-only
      {"GET", "/../secret.txt", ""},
      {"GET", "/%2e%2e/secret.txt", ""},
      {"GET", "/js/%2e%2e/%2e%2e/secret.txt", ""},
      {"GET", "/js/..%2f..%2fsecret.txt", ""},
      {"GET", "/js/app.js%00.html", ""},
      {"GET", "/%5c..%5csecret.txt", ""},
      {"PUT", "/api/v1/plan", "{}"},
      {"POST", "/api/v1/maps", png},
      {"POST", "/api/v1/maps?format=png&resolution=0.1", png},
      {"POST", "/api/v1/maps?name=../evil&format=png&resolution=0.1", png},
      {"POST", "/api/v1/maps?name=a%2Fb&format=png&resolution=0.1", png},
      {"POST", "/api/v1/maps?name=" + std::string(65, 'n') + "&format=png&resolution=0.1", png},
      {"POST", "/api/v1/maps?name=&format=png&resolution=0.1", png},
      {"POST", "/api/v1/maps?name=demo&format=png&resolution=0.1", png},  // a bundled id
      {"POST", "/api/v1/maps?name=up1&format=exe", png},
      {"POST", "/api/v1/maps?name=up1&format=PNG%00&resolution=0.1", png},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=abc", png},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=-1", png},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=nan", png},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=1e308", png},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=0", png},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=0.1&origin_x=x", png},
      {"POST", "/api/v1/maps?name=up1&format=png&yaml=%3A%3A%3A%3A", png},
      {"POST", "/api/v1/maps?name=up1&format=png&yaml=image%3A%20..%2F..%2Fsecret.png%0Aresolution%3A%200.1", png},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=0.1", ""},
      {"POST", "/api/v1/maps?name=up1&format=png&resolution=0.1", png},
      {"POST", "/api/v1/maps?name=up1&format=pcd&resolution=-0.1", "# .PCD v0.7\n"},
      {"POST", "/api/v1/maps?name=up1&format=pcd&up=sideways", "# .PCD v0.7\n"},
      {"POST", "/api/v1/maps?name=up1&format=pcd&level=1.5", "# .PCD v0.7\n"},
      {"POST", "/api/v1/maps?name=up1&format=pcd&level=-2", "# .PCD v0.7\n"},
      {"POST", "/api/v1/maps?name=up1&format=pcd&max_slope=90", "# .PCD v0.7\n"},
      {"POST", "/api/v1/maps?name=up1&format=pcd&max_step=nan", "# .PCD v0.7\n"},
      {"POST", "/api/v1/maps?name=up1&format=pcd&level_floor=2", "# .PCD v0.7\n"},
      {"POST", "/api/v1/maps?name=up1&format=pcd&resolution=0.1", std::string(3 << 20, 'x')},  // over this server's 2 MiB
  };
  return v;
}

int expect_targets_rejected(std::uint16_t port) {
  const auto cases = target_cases();
  for (const TargetCase& c : cases) {
    HttpReply r;
    try {
      r = http_request(port, c.method, c.target, c.body, kBinary);
    } catch (const std::exception& e) {
      if (c.body.size() <= (1u << 20)) ADD_FAILURE() << c.method << " " << c.target.substr(0, 80) << ": no answer (" << e.what() << ")";
      continue;  // an oversize body: see expect_rejected
    }
    EXPECT_TRUE(r.status >= 400 && r.status < 500) << c.method << " " << c.target.substr(0, 80) << " -> " << r.status;
    EXPECT_EQ(r.body.find("outside web/"), std::string::npos) << c.target;
    if (r.header("Content-Type").find("json") != std::string::npos || c.target.rfind("/api", 0) == 0) {
      json j;
      EXPECT_NO_THROW(j = r.json()) << c.target << " " << r.body.substr(0, 100);
      EXPECT_TRUE(j.contains("error")) << c.target;
    }
  }
  return static_cast<int>(cases.size());
}

// Each WebSocket command, mutated; every one is answered with an error message.
int expect_ws_rejected(std::uint16_t port) {
  json plan = kPlan, sim = kSimulate;
  plan["type"] = "plan";
  sim["type"] = "simulate";
  sim["speed"] = 2;
  const std::vector<json> commands = {
      plan,
      sim,
      {{"type", "set_speed"}, {"speed", 5}},
      {{"type", "add_obstacle"}, {"static", {{"circle", {30, 11.5}}, {"radius", 0.5}}}},
      {{"type", "add_obstacle"}, {"moving", {{"position", {50, 11.5}}, {"radius", 0.3}, {"velocity", {-0.5, 0}}}}},
      {{"type", "add_obstacle"}, {"agent", kSimulate["obstacles"]["agents"][0]}},
      {{"type", "move_obstacle"}, {"id", 7}, {"position", {45, 11.5}}},
      {{"type", "remove_obstacle"}, {"id", 7}},
  };
  WsClient ws(port);
  ws.read();  // hello
  int n = 0;
  auto rejected = [&](const std::string& text, const std::string& label) {
    ws.send_raw(text);
    const WsMessage m = ws.read();
    EXPECT_EQ(m.type(), "error") << label << ": " << text.substr(0, 120) << " -> " << m.data.substr(0, 200);
    if (m.type() == "error") {
      const std::string code = m.json()["error"]["code"];
      EXPECT_TRUE(code == "invalid_argument" || code == "invalid_format" || code == "too_large" || code == "not_found")
          << label << " " << code;
    }
    ++n;
  };
  for (const char* t : {"pause", "resume", "step", "cancel"}) {
    rejected(json{{"type", t}, {"bogus", 1}}.dump(), std::string("extra field on ") + t);
    rejected(json{{"type", t}, {"ref", 12}}.dump(), std::string("numeric ref on ") + t);
  }
  for (const json& c : commands) {
    const std::string type = c["type"];
    for (const Case& k : body_matrix(c, {}, {}, {})) {
      if (k.label.rfind("malformed", 0) == 0 && type != "plan") continue;  // once is enough
      if (k.label == "wrong value \"x\" at type") continue;                 // below
      if (k.label == "invalid UTF-8 in a string" || k.label == "invalid UTF-8 as a key") continue;  // the socket's own check
      if (k.label == "oversize body") continue;  // below: past the limit the socket closes
      rejected(k.body, type + ": " + k.label);
    }
    json wrong = c;
    wrong["type"] = "fly_" + type;
    rejected(wrong.dump(), "unknown type");
    json missing = c;
    missing.erase("type");
    rejected(missing.dump(), "no type");
  }
  rejected(replaced(sim.dump(), "\"speed\":2", "\"speed\":51"), "speed above the limit");
  rejected(replaced(sim.dump(), "\"speed\":2", "\"speed\":0"), "speed zero");
  rejected(replaced(plan.dump(), "\"plan\"", "\"plan\",\"ref\":\"" + std::string(65, 'r') + "\""), "long ref");
  // Still a working session.
  ws.send({{"type", "plan"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"options", {{"smoothing", "off"}}}});
  EXPECT_EQ(ws.read_until("done", [](const WsMessage&) {}).json()["status"], "found");
  {  // A message over the 1 MiB limit ends that session (1009), and only that one.
    WsClient big(port);
    big.read();
    // The server may close while the client is still sending (a broken pipe) or after.
    bool closed = false;
    try {
      big.send_raw("{\"type\":\"plan\",\"map\":\"" + std::string(2 << 20, 'a') + "\"}");
      big.read(10s);
    } catch (const std::exception&) {
      closed = true;
    }
    EXPECT_TRUE(closed);
    ++n;
  }
  ws.send({{"type", "cancel"}});
  EXPECT_EQ(ws.read().type(), "ack");  // the session is alive and answers
  return n;
}

// One raw TCP connection to the server, for what a well-behaved client would never send.
struct RawSocket {
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket sock{ioc};
  explicit RawSocket(std::uint16_t port) { sock.connect({boost::asio::ip::make_address("127.0.0.1"), port}); }
  void write(const std::string& s) { boost::asio::write(sock, boost::asio::buffer(s)); }
  // Reads until the server closes (or `limit` passes); returns what came.
  std::string read_to_close(std::chrono::milliseconds limit) {
    std::string got;
    sock.non_blocking(true);
    const auto end = std::chrono::steady_clock::now() + limit;
    char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
      boost::system::error_code ec;
      const std::size_t n = sock.read_some(boost::asio::buffer(buf), ec);
      if (ec == boost::asio::error::would_block) {
        std::this_thread::sleep_for(20ms);
        continue;
      }
      if (ec) return got + "<closed>";
      got.append(buf, n);
    }
    return got;
  }
};

TEST(BadInput, EveryRouteAndCommandRefusesEveryBadInputAndTheServerKeepsItsMemory) {
  TestServer s([](app::ServeConfig& c) {
    c.max_upload_bytes = 2 << 20;
    c.header_timeout_s = 1.0;
  });
  const auto plans = plan_cases();
  const auto sims = simulate_cases();
  const auto fits = fits_cases();
  const auto demonstrations = demonstration_cases();
  auto matrix = [&] {
    int n = expect_rejected(s.port(), "POST", "/api/v1/plan", plans);
    n += expect_rejected(s.port(), "POST", "/api/v1/simulate", sims);
    n += expect_rejected(s.port(), "POST", "/api/v1/fits", fits);
    n += expect_rejected(s.port(), "POST", "/api/v1/demonstration", demonstrations);
    n += expect_targets_rejected(s.port());
    n += expect_ws_rejected(s.port());
    EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);
    return n;
  };
  // Two rounds of warm-up: caches, pools and buffers reach their size (under ASan also its
  // quarantine of freed memory); then further rounds must not grow the process.
  const int cases = matrix();
  matrix();
  const std::size_t baseline = resident_bytes();
  const int rounds = std::getenv("DRIFT_BAD_INPUT_ROUNDS") ? std::atoi(std::getenv("DRIFT_BAD_INPUT_ROUNDS")) : 3;
  for (int round = 0; round < rounds; ++round) {
    matrix();
    std::cout << "round " << round + 1 << ": resident memory " << resident_bytes() / (1 << 20) << " MB\n";
  }
  const std::size_t after = resident_bytes();
  std::cout << "bad inputs tried: " << cases << " a round, " << rounds + 2 << " rounds; resident memory after two " << baseline / (1 << 20) << " MB -> "
            << after / (1 << 20) << " MB\n";
#ifndef DRIFT_UNDER_ASAN
  EXPECT_LT(after, baseline + (24u << 20)) << "memory grew over the rounds of the matrix";
#endif
  // Nothing of a refused upload is listed, and a good request still works.
  const json maps = http_get(s.port(), "/api/v1/maps").json()["maps"];
  for (const json& m : maps) EXPECT_TRUE(m["read_only"].get<bool>()) << m.dump();
  EXPECT_EQ(http_post_json(s.port(), "/api/v1/plan", kPlan).status, 200);
}

TEST(BadInput, SlowLorisHeadersAreCutOffWhileOthersAreServed) {
  TestServer s([](app::ServeConfig& c) { c.header_timeout_s = 1.0; });
  RawSocket slow(s.port());
  slow.write("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n");
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 8; ++i) {  // a header byte every 250 ms: never a whole request
    std::this_thread::sleep_for(250ms);
    boost::system::error_code ec;
    boost::asio::write(slow.sock, boost::asio::buffer("X"), ec);
    if (ec) break;
    EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);  // others are served meanwhile
  }
  const std::string got = slow.read_to_close(5s);
  EXPECT_NE(got.find("<closed>"), std::string::npos) << got;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 8s);
  EXPECT_EQ(got.find("200 OK"), std::string::npos);
  EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);
}

TEST(BadInput, HalfClosedAndTruncatedRequestsLeaveTheServerServing) {
  TestServer s([](app::ServeConfig& c) { c.header_timeout_s = 1.0; });
  {  // a whole request, then the client stops sending: it still gets its answer
    RawSocket r(s.port());
    r.write("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n");
    r.sock.shutdown(boost::asio::ip::tcp::socket::shutdown_send);
    const std::string got = r.read_to_close(5s);
    EXPECT_NE(got.find("200 OK"), std::string::npos) << got;
  }
  {  // half the headers, then a half-close
    RawSocket r(s.port());
    r.write("POST /api/v1/plan HTTP/1.1\r\nHost: x\r\nContent-Le");
    r.sock.shutdown(boost::asio::ip::tcp::socket::shutdown_send);
    EXPECT_NE(r.read_to_close(5s).find("<closed>"), std::string::npos);
  }
  {  // a body shorter than promised, then a half-close
    RawSocket r(s.port());
    r.write("POST /api/v1/plan HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"map\":");
    r.sock.shutdown(boost::asio::ip::tcp::socket::shutdown_send);
    EXPECT_EQ(r.read_to_close(5s).find("200 OK"), std::string::npos);
  }
  {  // garbage instead of HTTP
    RawSocket r(s.port());
    r.write(std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11) + std::string(300, '\xff') + "\r\n\r\n");
    const std::string got = r.read_to_close(5s);
    EXPECT_TRUE(got.find("400") != std::string::npos || got == "<closed>") << got;
  }
  {  // a WebSocket text frame of invalid UTF-8 fails that connection only (RFC 6455 8.1)
    WsClient ws(s.port());
    ws.read();
    ws.send_raw("{\"type\":\"pa\xff\xfe\"}");
    EXPECT_THROW(
        {
          for (int i = 0; i < 3; ++i) ws.read(5s);
        },
        std::runtime_error);
    WsClient again(s.port());
    EXPECT_EQ(again.read().type(), "hello");
  }
  EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);
}

}  // namespace
}  // namespace drift::test
