#pragma once
// JobRegistry: long work a request starts and a client follows by id (a cloud import).
// A job runs on the worker pool, reports its stage and progress, can be cancelled, and
// ends done (with its result), failed (with its error) or cancelled. Finished jobs are
// kept for a while for clients that poll late. Thread-safe.
#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "engine/cloud/import_params.hpp"
#include "engine/core/cancel_token.hpp"
#include "server/app/map_store.hpp"
#include "server/app/worker_pool.hpp"

namespace drift::app {

class JobRegistry {
 public:
  JobRegistry(MapStore& store, WorkerPool& pool) : store_(store), pool_(pool) {}
  ~JobRegistry();  // cancels what runs; the pool's join waits for it

  // Imports the cloud file (moved into the job; deleted when it ends) as map `map_id`,
  // which the caller has reserved in the store. Returns the job id. Throws ApiError(503)
  // when the pool is full (the file is deleted and the id released).
  std::string start_import(const std::string& map_id, const std::filesystem::path& cloud, const ImportParams& params);
  // {"id", "kind", "map", "state", "stage", "progress", "result" | "error"}; nullopt if unknown.
  std::optional<nlohmann::json> view(const std::string& id) const;
  // False for an unknown id; a finished job stays as it was.
  bool cancel(const std::string& id);
  void cancel_all();
  std::size_t running() const;

 private:
  struct Job {
    std::string id, kind, map, state = "queued", stage = "queued";
    double progress = 0.0;
    nlohmann::json result, error;
    CancelToken cancel;
  };
  void finish(Job& job);
  MapStore& store_;
  WorkerPool& pool_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::atomic<std::uint64_t> next_{1};
};

}  // namespace drift::app
