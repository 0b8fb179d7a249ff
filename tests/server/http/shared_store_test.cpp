// Several servers on one data dir (replicas behind a load balancer): each sees the others'
// maps within a second, two writers of one id get one 201 and one 409, and a start-up
// clean-up removes a dead writer's leftovers but leaves a live one's work alone.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/core/file_io.hpp"
#include "tests/server/http/test_server.hpp"
#include "tests/support/bundled_files.hpp"
#include "tests/support/test_client.hpp"

namespace drift::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;



HttpReply upload(std::uint16_t port, const std::string& name) {
  return http_request(port, "POST", "/api/v1/maps?name=" + name + "&format=png&resolution=0.1", demo_png(), kBinary);
}

// How long until a server answers `status` for GET `target` (up to 5 s).
std::chrono::milliseconds time_until(std::uint16_t port, const std::string& target, int status) {
  const auto t0 = std::chrono::steady_clock::now();
  while (http_get(port, target).status != status) {
    if (std::chrono::steady_clock::now() - t0 > 5s) break;
    std::this_thread::sleep_for(10ms);
  }
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
}

TEST(SharedStore, AMapUploadedOnOneServerIsListedAndPlannedOnAnotherWithinASecond) {
  const ScopedDir data_dir("shared_data");
  const fs::path& data = data_dir.path();
  TestServer a({}, data), b({}, data);
  ASSERT_EQ(http_get(b.port(), "/api/v1/maps/shared1").status, 404);
  ASSERT_EQ(upload(a.port(), "shared1").status, 201);
  const auto seen = time_until(b.port(), "/api/v1/maps/shared1", 200);
  EXPECT_LT(seen, 1000ms);
  std::cout << "an upload on one server is listed on the other after " << seen.count() << " ms\n";
  const HttpReply plan = http_post_json(b.port(), "/api/v1/plan", {{"map", "shared1"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}});
  EXPECT_EQ(plan.status, 200) << plan.body;
  // Deleted on b: gone from a within a second too.
  EXPECT_EQ(http_request(b.port(), "DELETE", "/api/v1/maps/shared1").status, 200);
  EXPECT_LT(time_until(a.port(), "/api/v1/maps/shared1", 404), 1000ms);
  EXPECT_EQ(upload(b.port(), "shared1").status, 201);  // and the id is free again
  fs::remove_all(data);
}

TEST(SharedStore, TwoServersRacingToWriteOneIdGetOne201AndOne409AndTheMapIsWhole) {
  const ScopedDir data_dir("shared_race");
  const fs::path& data = data_dir.path();
  TestServer a({}, data), b({}, data);
  for (int round = 0; round < 5; ++round) {
    const std::string id = "race" + std::to_string(round);
    int status_a = 0, status_b = 0;
    std::thread ta([&] { status_a = upload(a.port(), id).status; });
    std::thread tb([&] { status_b = upload(b.port(), id).status; });
    ta.join();
    tb.join();
    EXPECT_TRUE((status_a == 201 && status_b == 409) || (status_a == 409 && status_b == 201))
        << id << ": " << status_a << " and " << status_b;
    for (const TestServer* s : {&a, &b}) {
      EXPECT_LT(time_until(s->port(), "/api/v1/maps/" + id, 200), 1000ms);
      const HttpReply info = http_get(s->port(), "/api/v1/maps/" + id);
      EXPECT_EQ(info.json()["width"], 800) << id;
    }
  }
  for (const auto& e : fs::directory_iterator(data / "maps")) {
    EXPECT_NE(e.path().extension(), ".lock") << "a claim outlived its write: " << e.path();
  }
  fs::remove_all(data);
}

TEST(SharedStore, TheStartUpCleanUpRemovesADeadWritersLeftoversAndLeavesALiveOnesWorkAlone) {
  const ScopedDir data_dir("shared_cleanup");
  const fs::path& data = data_dir.path();
  fs::create_directories(data / "incoming");
  fs::create_directories(data / "maps");
  // A writer that has ended (a child that exited) and one that lives (this process).
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string me = writer_tag();
  const std::string dead = me.substr(0, me.find('~') + 1) + std::to_string(child);
  auto touch = [](const fs::path& p) { std::ofstream(p) << "x"; };
  touch(data / "incoming" / (dead + "-upload-1.part"));
  touch(data / "incoming" / (me + "-upload-2.part"));
  touch(data / "incoming" / "untagged-young.part");
  touch(data / "incoming" / "untagged-old.part");
  fs::last_write_time(data / "incoming" / "untagged-old.part", fs::file_time_type::clock::now() - std::chrono::hours(2));
  touch(data / "maps" / ("gone.yaml.tmp-" + dead + "-7"));
  touch(data / "maps" / ("busy.yaml.tmp-" + me + "-8"));
  // A map half written by the dead writer (its claim and image, no YAML), one by the live one.
  std::ofstream(data / "maps" / "half.lock") << dead;
  touch(data / "maps" / "half.png");
  std::ofstream(data / "maps" / "writing.lock") << me;
  touch(data / "maps" / "writing.png");
  {
    TestServer s({}, data);
    EXPECT_FALSE(fs::exists(data / "incoming" / (dead + "-upload-1.part")));
    EXPECT_TRUE(fs::exists(data / "incoming" / (me + "-upload-2.part")));
    EXPECT_TRUE(fs::exists(data / "incoming" / "untagged-young.part"));
    EXPECT_FALSE(fs::exists(data / "incoming" / "untagged-old.part"));
    EXPECT_FALSE(fs::exists(data / "maps" / ("gone.yaml.tmp-" + dead + "-7")));
    EXPECT_TRUE(fs::exists(data / "maps" / ("busy.yaml.tmp-" + me + "-8")));
    EXPECT_FALSE(fs::exists(data / "maps" / "half.lock"));
    EXPECT_FALSE(fs::exists(data / "maps" / "half.png"));
    EXPECT_TRUE(fs::exists(data / "maps" / "writing.lock"));
    EXPECT_TRUE(fs::exists(data / "maps" / "writing.png"));
    // The live writer's claim holds: the id is taken; the dead one's is free.
    EXPECT_EQ(upload(s.port(), "writing").status, 409);
    EXPECT_EQ(upload(s.port(), "half").status, 201);
  }
  fs::remove_all(data);
}

TEST(SharedStore, AnImportStartedOnOneServerIsFollowedOnAnother) {
  const ScopedDir data_dir("shared_jobs");
  const fs::path& data = data_dir.path();
  TestServer a({}, data), b({}, data);
  const std::string cloud = demo_cloud();
  const HttpReply up = http_request(a.port(), "POST", "/api/v1/maps?name=scanned&format=pcd", cloud, kBinary);
  ASSERT_EQ(up.status, 202) << up.body;
  const std::string id = up.json()["job"]["id"];
  EXPECT_EQ(id.size(), 20u);  // "job-" and 16 hex digits: unique across replicas
  nlohmann::json job;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  do {
    const HttpReply r = http_get(b.port(), "/api/v1/jobs/" + id);
    ASSERT_EQ(r.status, 200) << r.body;
    job = r.json();
    std::this_thread::sleep_for(50ms);
  } while (job["state"] != "done" && job["state"] != "failed" && std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(job["state"], "done") << job.dump();
  EXPECT_EQ(job["result"]["map"]["id"], "scanned");
  EXPECT_LT(time_until(b.port(), "/api/v1/maps/scanned", 200), 1000ms);
  EXPECT_EQ(http_get(b.port(), "/api/v1/jobs/job-0123456789abcdef").status, 404);
  EXPECT_EQ(http_get(b.port(), "/api/v1/jobs/..%2f..%2fetc%2fpasswd").status, 404);
  fs::remove_all(data);
}

TEST(SharedStore, AnImportIsCancelledThroughAnotherServer) {
  const ScopedDir data_dir("shared_cancel");
  const fs::path& data = data_dir.path();
  TestServer a({}, data), b({}, data);
  const std::string cloud = demo_cloud();
  const HttpReply up = http_request(a.port(), "POST", "/api/v1/maps?name=unwanted&format=pcd", cloud, kBinary);
  ASSERT_EQ(up.status, 202) << up.body;
  const std::string id = up.json()["job"]["id"];
  const HttpReply del = http_request(b.port(), "DELETE", "/api/v1/jobs/" + id);
  EXPECT_EQ(del.status, 200) << del.body;
  nlohmann::json job;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  do {
    job = http_get(b.port(), "/api/v1/jobs/" + id).json();
    std::this_thread::sleep_for(50ms);
  } while (job["state"] != "cancelled" && job["state"] != "done" && std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(job["state"], "cancelled");
  EXPECT_EQ(http_get(a.port(), "/api/v1/maps/unwanted").status, 404);
  EXPECT_FALSE(fs::exists(data / "jobs" / (id + ".cancel")));  // the request goes with the job
  EXPECT_EQ(http_request(b.port(), "DELETE", "/api/v1/jobs/" + id).status, 200);  // ended: stays as it was
  EXPECT_EQ(http_get(b.port(), "/api/v1/jobs/" + id).json()["state"], "cancelled");
  EXPECT_EQ(http_request(b.port(), "DELETE", "/api/v1/jobs/job-0123456789abcdef").status, 404);
  fs::remove_all(data);
}

TEST(SharedStore, AJobWhoseReplicaIsGoneIsMarkedFailedAndItsUploadRemoved) {
  const ScopedDir data_dir("shared_lost");
  const fs::path& data = data_dir.path();
  fs::create_directories(data / "jobs");
  fs::create_directories(data / "incoming");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string me = writer_tag();
  const std::string dead = me.substr(0, me.find('~') + 1) + std::to_string(child);
  const auto now = std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  auto job_file = [&](const std::string& id, const std::string& writer, long long heartbeat, const fs::path& upload) {
    std::ofstream(data / "jobs" / (id + ".json"))
        << nlohmann::json{{"id", id}, {"kind", "import"}, {"map", "m" + id.substr(16)}, {"state", "running"},
                          {"stage", "ground"}, {"progress", 0.5}, {"writer", writer}, {"heartbeat", heartbeat},
                          {"upload", upload.string()}}
               .dump();
  };
  const fs::path upload = data / "incoming" / (dead + "-upload-9.pcd");
  std::ofstream(upload) << "half a cloud";
  job_file("job-00000000000000a1", dead, now, upload);     // its process has ended
  job_file("job-00000000000000a2", "elsewhere~1", now - 60, "");  // another host, silent for a minute
  job_file("job-00000000000000a3", "elsewhere~1", now, "");  // another host, beating
  TestServer s({}, data);
  for (const char* lost : {"job-00000000000000a1", "job-00000000000000a2"}) {
    const nlohmann::json j = http_get(s.port(), std::string("/api/v1/jobs/") + lost).json();
    EXPECT_EQ(j["state"], "failed") << lost;
    EXPECT_EQ(j["error"]["code"], "replica_lost") << lost;
    EXPECT_FALSE(j.contains("writer")) << "internal fields stay internal";
  }
  EXPECT_FALSE(fs::exists(upload));
  EXPECT_EQ(http_get(s.port(), "/api/v1/jobs/job-00000000000000a3").json()["state"], "running");
  fs::remove_all(data);
}

TEST(SharedStore, WriterTagsNameTheirProcess) {
  const std::string me = writer_tag();
  EXPECT_EQ(writer_in_name("demo.yaml.tmp-" + me + "-123"), me);
  EXPECT_EQ(writer_in_name(me + "-upload-5.part"), me);
  EXPECT_EQ(writer_in_name("demo.yaml.tmp-123"), "");
  EXPECT_EQ(writer_in_name("upload-5.part"), "");
  EXPECT_FALSE(writer_gone(me));
  EXPECT_FALSE(writer_gone("another_host~1"));  // never known to be gone: only its age tells
  EXPECT_FALSE(writer_gone("garbage"));
}

}  // namespace
}  // namespace drift::test
