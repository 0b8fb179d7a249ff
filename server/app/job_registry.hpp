#pragma once
// JobRegistry: long work a request starts and a client follows by id (a cloud import).
// A job runs on the worker pool, reports its stage and progress, can be cancelled, and
// ends done (with its result), failed (with its error) or cancelled. Finished jobs are
// kept for a while for clients that poll late. Thread-safe.
//
// Every job's state is also a file, <data-dir>/jobs/<id>.json (written atomically, with its
// writer and a heartbeat every few seconds while it runs), so any replica on the same data
// dir answers for it. A job whose heartbeat stopped (its replica died) is marked failed
// ("replica lost") by whoever reads it next, and its half-written files are removed.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "engine/cloud/import_params.hpp"
#include "engine/core/cancel_token.hpp"
#include "server/app/map_store.hpp"
#include "server/app/worker_pool.hpp"

namespace drift::app {

class JobRegistry {
 public:
  JobRegistry(MapStore& store, WorkerPool& pool);
  ~JobRegistry();  // cancels what runs; the pool's join waits for it

  // A running job's file is rewritten at least this often; one silent for kLostAfter is lost.
  static constexpr std::chrono::seconds kHeartbeat{2}, kLostAfter{15};
  // How often a running job looks for a cancel request from another replica.
  static constexpr std::chrono::milliseconds kCancelPoll{200};

  // Imports the cloud file (moved into the job; deleted when it ends) as map `map_id`,
  // which the caller has reserved in the store. Returns the job id. Throws ApiError(503)
  // when the pool is full (the file is deleted and the id released).
  std::string start_import(const std::string& map_id, const std::filesystem::path& cloud, const ImportParams& params);
  // {"id", "kind", "map", "state", "stage", "progress", "result" | "error"}; nullopt if unknown
  // here and in the jobs folder.
  std::optional<nlohmann::json> view(const std::string& id) const;
  // False for an id unknown here and in the jobs folder; a finished job stays as it was.
  // Another replica's running job gets a request file, <id>.cancel, which its replica acts
  // on at its next heartbeat.
  bool cancel(const std::string& id);
  void cancel_all();
  std::size_t running() const;

 private:
  enum class JobState { Queued, Running, Done, Failed, Cancelled };
  static const char* to_string(JobState s);
  static bool finished(JobState s) { return s == JobState::Done || s == JobState::Failed || s == JobState::Cancelled; }
  struct Job {
    std::string id, kind, map, stage = "queued";
    JobState state = JobState::Queued;
    double progress = 0.0;
    nlohmann::json result, error;
    CancelToken cancel;
    std::filesystem::path upload;  // the cloud file it reads: removed if its replica is lost
  };
  nlohmann::json job_json(const Job& j) const;    // caller holds mutex_
  void save(const Job& j) const;                  // caller holds mutex_; best effort
  std::filesystem::path file_of(const std::string& id) const { return dir_ / (id + ".json"); }
  std::filesystem::path cancel_request_of(const std::string& id) const { return dir_ / (id + ".cancel"); }
  void heartbeat_loop();

  MapStore& store_;
  WorkerPool& pool_;
  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread heartbeat_;
};

}  // namespace drift::app
