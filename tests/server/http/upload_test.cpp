// Uploads: ROS maps and point clouds into the store, import jobs, restarts, and crashes in
// the middle (a real `drift serve` process killed with SIGKILL).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/core/file_io.hpp"
#include "tests/server/http/test_server.hpp"
#include "tests/support/bundled_files.hpp"
#include "tests/support/test_client.hpp"

namespace drift::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

json wait_for_job(std::uint16_t port, const std::string& id, std::vector<double>* progress = nullptr) {
  for (int i = 0; i < 1200; ++i) {
    const json j = http_get(port, "/api/v1/jobs/" + id).json();
    if (progress) progress->push_back(j["progress"].get<double>());
    const std::string state = j["state"];
    if (state != "queued" && state != "running") return j;
    std::this_thread::sleep_for(100ms);
  }
  return {};
}

TEST(Upload, RosMapBecomesAMapThatPlansAndSurvivesARestart) {
  const ScopedDir data_dir("upload_data");
  const fs::path& data = data_dir.path();
  {
    TestServer s({}, data);
    const std::string yaml = "image: whatever.png\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::string escaped;
    for (char c : yaml) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(c));
      escaped += buf;
    }
    const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=copy&format=png&yaml=" + escaped, demo_png(), kBinary);
    ASSERT_EQ(up.status, 201) << up.body;
    EXPECT_EQ(up.json()["map"]["width"], 800);
    EXPECT_EQ(up.json()["map"]["source"], "upload");
    EXPECT_EQ(up.header("Location"), "/api/v1/maps/copy");
    // The same name again, a bundled name, and a bad one.
    EXPECT_EQ(http_request(s.port(), "POST", "/api/v1/maps?name=copy&format=png&resolution=0.1", demo_png(), kBinary).status, 409);
    EXPECT_EQ(http_request(s.port(), "POST", "/api/v1/maps?name=demo&format=png&resolution=0.1", demo_png(), kBinary).status, 409);
    EXPECT_EQ(http_request(s.port(), "POST", "/api/v1/maps?name=..%2Fx&format=png&resolution=0.1", demo_png(), kBinary).status, 400);
    EXPECT_EQ(http_request(s.port(), "POST", "/api/v1/maps?name=x&format=gif&resolution=0.1", demo_png(), kBinary).status, 400);
    EXPECT_EQ(http_request(s.port(), "POST", "/api/v1/maps?name=x&format=png", demo_png(), kBinary).status, 400);
    const HttpReply corrupt = http_request(s.port(), "POST", "/api/v1/maps?name=broken&format=png&resolution=0.1",
                                           "not a png at all", kBinary);
    EXPECT_EQ(corrupt.status, 400) << corrupt.body;
    EXPECT_EQ(http_get(s.port(), "/api/v1/maps/broken").status, 404);
    const HttpReply plan = http_post_json(s.port(), "/api/v1/plan", {{"map", "copy"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}});
    EXPECT_EQ(plan.status, 200);
  }
  {
    TestServer s({}, data);  // a restart on the same data dir
    const HttpReply m = http_get(s.port(), "/api/v1/maps/copy");
    ASSERT_EQ(m.status, 200);
    EXPECT_EQ(m.json()["source"], "upload");
    EXPECT_EQ(http_request(s.port(), "DELETE", "/api/v1/maps/copy").status, 200);
    EXPECT_EQ(http_get(s.port(), "/api/v1/maps/copy").status, 404);
  }
  {
    TestServer s({}, data);
    EXPECT_EQ(http_get(s.port(), "/api/v1/maps/copy").status, 404);
    for (const auto& e : fs::directory_iterator(data / "maps")) ADD_FAILURE() << "left in maps/: " << e.path();
    for (const auto& e : fs::directory_iterator(data / "incoming")) ADD_FAILURE() << "left in incoming/: " << e.path();
  }
  fs::remove_all(data);
}

TEST(Upload, CloudImportJobReachesDoneAndTheMapPlansAndSurvivesARestart) {
  const ScopedDir data_dir("cloud_data");
  const fs::path& data = data_dir.path();
  auto server = std::make_unique<TestServer>(std::function<void(app::ServeConfig&)>{}, data);
  TestServer& s = *server;
  const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=scanned&format=pcd", demo_cloud(), kBinary);
  ASSERT_EQ(up.status, 202) << up.body;
  const std::string job = up.json()["job"]["id"];
  std::vector<double> progress;
  const json done = wait_for_job(s.port(), job, &progress);
  ASSERT_EQ(done["state"], "done") << done;
  EXPECT_DOUBLE_EQ(done["progress"].get<double>(), 1.0);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_EQ(done["result"]["map"]["source"], "cloud");
  EXPECT_GT(done["result"]["report"]["free_cells"].get<long>(), 10000);
  const HttpReply plan = http_post_json(s.port(), "/api/v1/plan", {{"map", "scanned"}, {"start", {6, 11.5}}, {"goal", {74, 31.5}}});
  EXPECT_EQ(plan.status, 200) << plan.body;
  EXPECT_EQ(http_get(s.port(), "/api/v1/jobs/job-999").status, 404);
  server.reset();
  TestServer again({}, data);
  EXPECT_EQ(http_get(again.port(), "/api/v1/maps/scanned").json()["source"], "cloud");
  const HttpReply replan = http_post_json(again.port(), "/api/v1/plan", {{"map", "scanned"}, {"start", {6, 11.5}}, {"goal", {74, 31.5}}});
  EXPECT_EQ(replan.json()["path"], plan.json()["path"]);
  fs::remove_all(data);
}

TEST(Upload, TheRoadwayGraphIsServedOnceTheImportHasWrittenTheMap) {
  TestServer s;
  const HttpReply demo = http_get(s.port(), "/api/v1/maps/demo/graph");
  ASSERT_EQ(demo.status, 200) << demo.body;
  const json g = demo.json();
  EXPECT_EQ(g["type"], "FeatureCollection");
  std::vector<json> nodes;
  for (const json& f : g["features"]) {
    if (f["geometry"]["type"] == "Point") nodes.push_back(f);
  }
  EXPECT_EQ(nodes.size(), g["junctions"].get<std::size_t>() + g["dead_ends"].get<std::size_t>());
  std::size_t lines = 0;
  for (const json& f : g["features"]) {
    if (f["geometry"]["type"] != "LineString") continue;
    ++lines;
    const json& p = f["properties"];
    // A segment runs from its `from` node's point to its `to` node's.
    ASSERT_LT(p["from"].get<std::size_t>(), nodes.size());
    ASSERT_LT(p["to"].get<std::size_t>(), nodes.size());
    EXPECT_EQ(f["geometry"]["coordinates"].front(), nodes[p["from"].get<std::size_t>()]["geometry"]["coordinates"]);
    EXPECT_EQ(f["geometry"]["coordinates"].back(), nodes[p["to"].get<std::size_t>()]["geometry"]["coordinates"]);
    EXPECT_GT(p["length_m"].get<double>(), 0);
    EXPECT_LE(p["min_width_m"].get<double>(), p["mean_width_m"].get<double>());
  }
  EXPECT_EQ(lines, g["edges"].get<std::size_t>());
  EXPECT_GT(lines, 10u);

  // While an import is writing a map, its graph is a 409 that says so; then it is served.
  const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=scanned&format=pcd", demo_cloud(), kBinary);
  ASSERT_EQ(up.status, 202) << up.body;
  const HttpReply early = http_get(s.port(), "/api/v1/maps/scanned/graph");
  EXPECT_EQ(early.status, 409) << early.body;
  EXPECT_NE(early.body.find("being prepared"), std::string::npos) << early.body;
  EXPECT_EQ(wait_for_job(s.port(), up.json()["job"]["id"])["state"], "done");
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/scanned/graph").status, 200);
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/nothing/graph").status, 404);
  EXPECT_EQ(http_request(s.port(), "POST", "/api/v1/maps/demo/graph", "{}").status, 405);
}

TEST(Upload, CorruptCloudFailsItsJobAndLeavesNoMap) {
  TestServer s;
  const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=junk&format=pcd",
                                    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y\nSIZE 4\nbroken", kBinary);
  ASSERT_EQ(up.status, 202) << up.body;
  const json done = wait_for_job(s.port(), up.json()["job"]["id"]);
  EXPECT_EQ(done["state"], "failed");
  EXPECT_EQ(done["error"]["code"], "invalid_format") << done;
  EXPECT_EQ(http_get(s.port(), "/api/v1/maps/junk").status, 404);
  // The name is free again.
  const HttpReply again = http_request(s.port(), "POST", "/api/v1/maps?name=junk&format=png&resolution=0.1", demo_png(), kBinary);
  EXPECT_EQ(again.status, 201);
}

TEST(Upload, CancelledImportLeavesNoMap) {
  TestServer s([](app::ServeConfig& c) { c.workers = 1; });
  const HttpReply up = http_request(s.port(), "POST", "/api/v1/maps?name=cancelled&format=pcd", demo_cloud(), kBinary);
  ASSERT_EQ(up.status, 202);
  const std::string job = up.json()["job"]["id"];
  EXPECT_EQ(http_request(s.port(), "DELETE", "/api/v1/jobs/" + job).status, 200);
  const json done = wait_for_job(s.port(), job);
  EXPECT_TRUE(done["state"] == "cancelled" || done["state"] == "done") << done;
  if (done["state"] == "cancelled") {
    EXPECT_EQ(http_get(s.port(), "/api/v1/maps/cancelled").status, 404);
  }
}

TEST(Upload, TooLargeIsRefused) {
  TestServer s([](app::ServeConfig& c) { c.max_upload_bytes = 1 << 20; });
  const HttpReply r = http_request(s.port(), "POST", "/api/v1/maps?name=big&format=pcd", std::string(2 << 20, 'x'), kBinary);
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(r.json()["error"]["code"], "too_large");
  EXPECT_EQ(http_get(s.port(), "/api/v1/health").status, 200);
}

// --- a real process, killed -------------------------------------------------------------

class ServerProcess {
 public:
  explicit ServerProcess(const fs::path& data) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 2);
      ::close(fds[0]);
      ::execl(DRIFT_BINARY, DRIFT_BINARY, "serve", "--port", "0", "--data-dir", data.c_str(), "--maps-dir", DRIFT_MAPS_DIR,
              "--quiet", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    // "drift serve: listening on http://127.0.0.1:PORT/ ..."
    std::string line;
    char c;
    while (::read(fds[0], &c, 1) == 1 && c != '\n') line.push_back(c);
    ::close(fds[0]);
    const auto at = line.find("127.0.0.1:");
    if (at == std::string::npos) throw std::runtime_error("server did not start: " + line);
    port_ = static_cast<std::uint16_t>(std::stoi(line.substr(at + 10)));
  }
  ~ServerProcess() { kill(SIGKILL); }
  std::uint16_t port() const { return port_; }
  void kill(int sig) {
    if (pid_ <= 0) return;
    ::kill(pid_, sig);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  std::uint16_t port_ = 0;
};

TEST(CrashSafety, KilledDuringAnUploadAndAnImportLeavesEveryEarlierMapAndNoPartialOne) {
  const ScopedDir data_dir("crash_data");
  const fs::path& data = data_dir.path();
  {
    ServerProcess p(data);
    ASSERT_EQ(http_request(p.port(), "POST", "/api/v1/maps?name=earlier&format=png&resolution=0.1", demo_png(), kBinary).status, 201);
    // Half an upload: the headers promise 8 MB, 1 MB arrives, then the server dies.
    boost::asio::io_context ioc;
    boost::asio::ip::tcp::socket sock(ioc);
    sock.connect({boost::asio::ip::make_address("127.0.0.1"), p.port()});
    const std::string head = "POST /api/v1/maps?name=partial&format=pcd HTTP/1.1\r\nHost: x\r\nContent-Length: 8388608\r\n\r\n";
    boost::asio::write(sock, boost::asio::buffer(head));
    boost::asio::write(sock, boost::asio::buffer(std::string(1 << 20, 'x')));
    // And an import under way.
    const HttpReply up = http_request(p.port(), "POST", "/api/v1/maps?name=importing&format=pcd", demo_cloud(), kBinary);
    ASSERT_EQ(up.status, 202);
    std::this_thread::sleep_for(300ms);
    p.kill(SIGKILL);
  }
  {
    ServerProcess p(data);
    const json maps = http_get(p.port(), "/api/v1/maps").json()["maps"];
    std::vector<std::string> ids;
    for (const json& m : maps) ids.push_back(m["id"]);
    EXPECT_NE(std::find(ids.begin(), ids.end(), "earlier"), ids.end());
    EXPECT_EQ(std::find(ids.begin(), ids.end(), "partial"), ids.end());
    // The import may have finished before the kill; if it did not, nothing of it shows.
    const HttpReply earlier = http_post_json(p.port(), "/api/v1/plan", {{"map", "earlier"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}});
    EXPECT_EQ(earlier.status, 200);
    EXPECT_TRUE(fs::is_empty(data / "incoming"));
    for (const auto& e : fs::directory_iterator(data / "maps")) {
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
  }
  fs::remove_all(data);
}

// The map write itself: a ROS map upload of the largest bundled image (its decode, the
// planning map and the files renamed into place), killed at a series of moments from the
// first byte to well after the answer. Each time, after a restart, every earlier map is
// intact and the new one is either whole (it plans) or absent, never partial. The process
// restarted to check one write carries the next one, so each moment costs one start.
TEST(CrashSafety, KilledAtAnyMomentOfAMapWriteLeavesTheMapWholeOrAbsent) {
  const ScopedDir data_dir("crash_write");
  const fs::path& data = data_dir.path();
  const std::string png = read_file(bundled_map_file("mine_b.png"), 1 << 26);
  auto p = std::make_unique<ServerProcess>(data);
  ASSERT_EQ(http_request(p->port(), "POST", "/api/v1/maps?name=earlier&format=png&resolution=0.1", demo_png(), kBinary).status, 201);
  int whole = 0, absent = 0;
  for (int delay_ms : {0, 5, 15, 30, 60, 100, 150, 250, 400, 1000, 3000}) {
    const std::string id = "write" + std::to_string(delay_ms);
    std::thread upload([&, port = p->port()] {
      try {
        http_request(port, "POST", "/api/v1/maps?name=" + id + "&format=png&resolution=0.1", png, kBinary);
      } catch (const std::exception&) {
        // the server died under it
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    p->kill(SIGKILL);
    upload.join();
    p = std::make_unique<ServerProcess>(data);
    const json maps = http_get(p->port(), "/api/v1/maps").json()["maps"];
    bool earlier = false, present = false;
    for (const json& m : maps) {
      earlier |= m["id"] == "earlier";
      present |= m["id"] == id;
    }
    EXPECT_TRUE(earlier) << delay_ms;
    EXPECT_EQ(http_post_json(p->port(), "/api/v1/plan", {{"map", "earlier"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}}).status, 200);
    if (present) {
      ++whole;
      const json info = http_get(p->port(), "/api/v1/maps/" + id).json();
      EXPECT_EQ(info["width"], 2000) << delay_ms;
      EXPECT_EQ(info["height"], 1200) << delay_ms;
      EXPECT_EQ(http_post_json(p->port(), "/api/v1/plan", {{"map", id}, {"start", {4.05, 12.55}}, {"goal", {195.95, 82.05}}}).status, 200)
          << delay_ms;
    } else {
      ++absent;
      for (const auto& e : fs::directory_iterator(data / "maps"))
        EXPECT_EQ(e.path().stem().string().rfind(id, 0), std::string::npos) << "a partial map: " << e.path();
    }
    for (const auto& e : fs::directory_iterator(data / "maps"))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    EXPECT_TRUE(fs::is_empty(data / "incoming"));
  }
  p.reset();
  std::cout << "killed mid-write 11 times: " << whole << " maps whole, " << absent << " absent, none partial\n";
  EXPECT_GT(whole, 0);  // the series reaches past the write
  EXPECT_GT(absent, 0);  // and starts before it
  fs::remove_all(data);
}

TEST(GracefulShutdown, StopsWithSessionsOpenAndARequestInFlight) {
  auto s = std::make_unique<TestServer>();
  WsClient ws(s->port());
  ws.read();
  ws.send({{"type", "simulate"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"speed", 1}});
  std::thread plan([port = s->port()] {
    http_post_json(port, "/api/v1/plan", {{"map", "mine_b"}, {"start", {5, 15}}, {"goal", {190, 100}}});
  });
  std::this_thread::sleep_for(200ms);
  const auto t0 = std::chrono::steady_clock::now();
  s->stop();
  plan.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 15s);  // bounded, not hanging
}

TEST(GracefulShutdown, AnswersAPlanStillComputingWhenNothingElseIsPending) {
  // The only thing in flight is a plan on a worker (mine_b end to end, its planning map
  // built on the way): the event loop has no operation pending meanwhile, and once lost
  // it for good, so the client waited for ever.
  auto s = std::make_unique<TestServer>();
  int status = 0;
  std::thread plan([port = s->port(), &status] {
    status = http_post_json(port, "/api/v1/plan", {{"map", "mine_b"}, {"start", {4.05, 12.55}}, {"goal", {195.95, 82.05}}})
                 .status;
  });
  std::this_thread::sleep_for(100ms);
  s->stop();
  plan.join();
  EXPECT_EQ(status, 200);
}

}  // namespace
}  // namespace drift::test
