// drift_soak: many clients at once against a running `drift serve`, for a set time, over
// loopback: planners (REST plans between random free cells of the demo map), simulators
// (WebSocket runs, restarted when they end) and uploaders (ROS maps and point clouds
// uploaded, imported, planned on and deleted). Every 5 s it prints a JSON line with the
// requests, errors, plan latency and the server's resident memory; at the end a summary.
// Exit code 1 when anything failed.
//
//   drift_soak --port P --pid SERVER_PID --seconds 60 [--planners 4] [--simulators 4]
//              [--uploaders 1] --png maps/demo.png --cloud SMALL.pcd
#include <atomic>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "bench/load_stats.hpp"
#include "tests/support/test_client.hpp"

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  std::mutex mutex;
  std::vector<double> plan_ms;  // since the last sample
  std::vector<double> all_plan_ms;
  std::atomic<long> plans{0}, no_path{0}, frames{0}, runs{0}, uploads{0}, imports{0}, deletes{0}, errors{0};
  void error(const std::string& what) {
    ++errors;
    const std::lock_guard lock(mutex);
    std::cerr << "soak error: " << what.substr(0, 300) << "\n";
  }
};

using drift::bench::percentile;
using drift::bench::rss_of;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The demo map's free cells, from the binary grid, as world points.
std::vector<std::pair<double, double>> free_points(int port) {
  drift::test::HttpConnection http(static_cast<std::uint16_t>(port));
  const auto res = http.request("GET", "/api/v1/maps/demo/grid?format=binary");
  const std::string& b = res.body;
  std::uint32_t w, h;
  double geo[3];
  std::memcpy(&w, b.data() + 8, 4);
  std::memcpy(&h, b.data() + 12, 4);
  std::memcpy(geo, b.data() + 16, sizeof geo);
  std::vector<std::pair<double, double>> pts;
  for (std::uint32_t y = 0; y < h; y += 7)
    for (std::uint32_t x = 0; x < w; x += 7)
      if (b[40 + y * w + x] == 0) pts.push_back({geo[1] + (x + 0.5) * geo[0], geo[2] + (y + 0.5) * geo[0]});
  return pts;
}

void planner(int port, int seed, Clock::time_point end, const std::vector<std::pair<double, double>>& pts, Stats& st) {
  drift::test::HttpConnection http(static_cast<std::uint16_t>(port));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  while (Clock::now() < end) {
    const auto a = pts[pick(rng)], b = pts[pick(rng)];
    const std::string body = json{{"map", "demo"}, {"start", {a.first, a.second}}, {"goal", {b.first, b.second}}}.dump();
    try {
      const auto t0 = Clock::now();
      const auto res = http.request("POST", "/api/v1/plan", body);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      const int s = res.status;
      // 422 (no path, between cells the inflated grid cuts apart) and 400 (a cell too near
      // a wall for the robot) are answers; anything else is a failure.
      if (s == 200) {
        ++st.plans;
        const std::lock_guard lock(st.mutex);
        st.plan_ms.push_back(ms);
        st.all_plan_ms.push_back(ms);
      } else if (s == 422 || s == 400) {
        ++st.no_path;
      } else {
        st.error("plan " + std::to_string(s) + " " + res.body);
      }
    } catch (const std::exception& e) {
      st.error(std::string("plan: ") + e.what());
    }
  }
}

void simulator(int port, Clock::time_point end, Stats& st) {
  const std::string request =
      json{{"type", "simulate"}, {"map", "demo"}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}, {"speed", 25},
           {"candidates", true},
           {"obstacles", {{"moving", {{{"position", {50, 11.5}}, {"radius", 0.3}, {"velocity", {-0.3, 0}}}}}}}}
          .dump();
  while (Clock::now() < end) {
    try {
      drift::test::WsClient ws(static_cast<std::uint16_t>(port));
      ws.send_raw(request);
      for (;;) {
        const drift::test::WsMessage msg = ws.read();
        const json m = json::parse(msg.data, nullptr, false);
        const std::string type = m.is_object() ? m.value("type", "") : "";
        if (type == "frame") ++st.frames;
        if (type == "error") st.error("simulation: " + m.dump());
        if (type == "done") {
          ++st.runs;
          break;
        }
        if (Clock::now() >= end) break;
      }
      ws.close();
    } catch (const std::exception& e) {
      if (Clock::now() < end) st.error(std::string("simulation: ") + e.what());
    }
  }
}

void uploader(int port, int index, Clock::time_point end, const std::string& png, const std::string& cloud, Stats& st) {
  drift::test::HttpConnection http(static_cast<std::uint16_t>(port));
  for (int n = 0; Clock::now() < end; ++n) {
    const std::string id = "soak_" + std::to_string(index) + "_" + std::to_string(n);
    const bool is_cloud = n % 3 == 2;
    try {
      const std::string target = is_cloud ? "/api/v1/maps?name=" + id + "&format=pcd"
                                          : "/api/v1/maps?name=" + id + "&format=png&resolution=0.1";
      const auto up = http.request("POST", target, is_cloud ? cloud : png);
      if (up.status != (is_cloud ? 202 : 201)) {
        st.error("upload " + std::to_string(up.status) + " " + up.body);
        continue;
      }
      ++st.uploads;
      if (is_cloud) {
        const std::string job = json::parse(up.body)["job"]["id"];
        for (;;) {
          const json j = json::parse(http.request("GET", "/api/v1/jobs/" + job).body);
          if (j["state"] == "done") break;
          if (j["state"] != "queued" && j["state"] != "running") throw std::runtime_error("import " + j.dump());
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        ++st.imports;
      }
      const auto info = http.request("GET", "/api/v1/maps/" + id);
      if (info.status != 200) st.error("map info " + std::to_string(info.status));
      const auto del = http.request("DELETE", "/api/v1/maps/" + id);
      if (del.status == 200) ++st.deletes;
      else st.error("delete " + std::to_string(del.status) + " " + del.body);
    } catch (const std::exception& e) {
      st.error(std::string("upload: ") + e.what());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i + 1 < argc; i += 2) a[std::string(argv[i]).substr(2)] = argv[i + 1];
  for (const char* k : {"port", "pid", "seconds", "png", "cloud"})
    if (!a.count(k)) {
      std::cerr << "usage: drift_soak --port P --pid PID --seconds S --png MAP.png --cloud SMALL.pcd "
                   "[--planners 4] [--simulators 4] [--uploaders 1]\n";
      return 2;
    }
  const int port = std::stoi(a["port"]), pid = std::stoi(a["pid"]);
  const double seconds = std::stod(a["seconds"]);
  const int planners = a.count("planners") ? std::stoi(a["planners"]) : 4;
  const int simulators = a.count("simulators") ? std::stoi(a["simulators"]) : 4;
  const int uploaders = a.count("uploaders") ? std::stoi(a["uploaders"]) : 1;
  const std::string png = read_file(a["png"]), cloud = read_file(a["cloud"]);
  const auto pts = free_points(port);
  Stats st;
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::vector<std::thread> threads;
  for (int i = 0; i < planners; ++i) threads.emplace_back(planner, port, i + 1, end, std::cref(pts), std::ref(st));
  for (int i = 0; i < simulators; ++i) threads.emplace_back(simulator, port, end, std::ref(st));
  for (int i = 0; i < uploaders; ++i) threads.emplace_back(uploader, port, i, end, std::cref(png), std::cref(cloud), std::ref(st));
  json samples = json::array();
  const std::size_t rss0 = rss_of(pid);
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::seconds(5));
    std::vector<double> window;
    {
      const std::lock_guard lock(st.mutex);
      window.swap(st.plan_ms);
    }
    const json s = {{"t_s", std::round(std::chrono::duration<double>(Clock::now() - start).count())},
                    {"rss_mb", std::round(static_cast<double>(rss_of(pid)) / 1048576.0 * 10) / 10},
                    {"plans", st.plans.load()},
                    {"frames", st.frames.load()},
                    {"uploads", st.uploads.load()},
                    {"errors", st.errors.load()},
                    {"plan_ms_p50", std::round(percentile(window, 0.5) * 10) / 10},
                    {"plan_ms_p99", std::round(percentile(window, 0.99) * 10) / 10}};
    std::cout << s.dump() << std::endl;
    samples.push_back(s);
  }
  for (auto& t : threads) t.join();
  const json summary = {
      {"seconds", seconds},
      {"clients", {{"planners", planners}, {"simulators", simulators}, {"uploaders", uploaders}}},
      {"plans", st.plans.load()},
      {"plans_without_path", st.no_path.load()},
      {"plan_ms", {{"p50", percentile(st.all_plan_ms, 0.5)}, {"p99", percentile(st.all_plan_ms, 0.99)}}},
      {"simulation_runs", st.runs.load()},
      {"frames", st.frames.load()},
      {"uploads", st.uploads.load()},
      {"imports", st.imports.load()},
      {"deletes", st.deletes.load()},
      {"errors", st.errors.load()},
      {"server_rss_mb", {{"start", static_cast<double>(rss0) / 1048576.0},
                         {"end", static_cast<double>(rss_of(pid)) / 1048576.0}}}};
  std::cout << summary.dump(2) << std::endl;
  return st.errors == 0 ? 0 : 1;
}
