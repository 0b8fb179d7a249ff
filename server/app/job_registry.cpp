#include "server/app/job_registry.hpp"

#include <algorithm>

#include "engine/cloud/cloud_import.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "server/app/api_error.hpp"
#include "server/app/map_json.hpp"
#include "server/app/random_id.hpp"
#include "server/codec/engine_json.hpp"

namespace drift::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kKeptJobs = 256;

class JobProgress : public ImportObserver {
 public:
  JobProgress(std::mutex& m, std::string& stage, double& progress) : m_(m), stage_(stage), progress_(progress) {}
  void on_progress(const std::string& stage, double fraction) override {
    std::lock_guard lock(m_);
    stage_ = stage;
    progress_ = fraction;
  }

 private:
  std::mutex& m_;
  std::string& stage_;
  double& progress_;
};

json error_json(const std::string& code, const std::string& message) { return {{"code", code}, {"message", message}}; }

// A state as another replica's job file has it.
bool finished_in_file(const std::string& state) { return state == "done" || state == "failed" || state == "cancelled"; }

// "job-" and 16 hex digits: unique across replicas, and never a path.
bool is_job_id(const std::string& id) { return id.rfind("job-", 0) == 0 && is_hex_id(std::string_view(id).substr(4)); }

std::string new_job_id() { return "job-" + random_hex_id(); }

std::int64_t unix_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

const char* JobRegistry::to_string(JobState s) {
  switch (s) {
    case JobState::Queued: return "queued";
    case JobState::Running: return "running";
    case JobState::Done: return "done";
    case JobState::Failed: return "failed";
    case JobState::Cancelled: return "cancelled";
  }
  return "failed";
}

JobRegistry::JobRegistry(MapStore& store, WorkerPool& pool)
    : store_(store), pool_(pool), dir_(store.data_dir() / "jobs") {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw EngineError(ErrorCode::IoError, "cannot create " + dir_.string() + ": " + ec.message());
  heartbeat_ = std::thread([this] { heartbeat_loop(); });
}

JobRegistry::~JobRegistry() {
  cancel_all();
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  heartbeat_.join();
}

json JobRegistry::job_json(const Job& j) const {
  json out = {{"id", j.id}, {"kind", j.kind}, {"map", j.map}, {"state", to_string(j.state)}, {"stage", j.stage},
              {"progress", j.progress}};
  if (!j.result.is_null()) out["result"] = j.result;
  if (!j.error.is_null()) out["error"] = j.error;
  return out;
}

void JobRegistry::save(const Job& j) const {
  json file = job_json(j);
  file["writer"] = writer_tag();
  file["heartbeat"] = unix_now();
  file["upload"] = j.upload.string();
  try {
    write_file_atomically(file_of(j.id).string(), file.dump());
  } catch (const std::exception&) {
    // The job goes on; only other replicas see it late.
  }
}

void JobRegistry::heartbeat_loop() {
  std::unique_lock lock(mutex_);
  auto saved = std::chrono::steady_clock::now();
  while (!stopping_) {
    wake_.wait_for(lock, kCancelPoll);
    if (stopping_) break;
    const bool beat = std::chrono::steady_clock::now() - saved >= kHeartbeat;
    if (beat) saved = std::chrono::steady_clock::now();
    for (const auto& [id, job] : jobs_) {
      if (finished(job->state)) continue;
      std::error_code ec;
      if (fs::exists(cancel_request_of(id), ec)) job->cancel.cancel();  // asked through another replica
      if (beat) save(*job);
    }
  }
}

std::string JobRegistry::start_import(const std::string& map_id, const fs::path& cloud, const ImportParams& params) {
  auto job = std::make_shared<Job>();
  job->id = new_job_id();
  job->upload = cloud;
  job->kind = "import";
  job->map = map_id;
  {
    std::lock_guard lock(mutex_);
    // Forget the oldest finished jobs first.
    for (auto it = jobs_.begin(); jobs_.size() >= kKeptJobs && it != jobs_.end();) {
      it = finished(it->second->state) ? jobs_.erase(it) : std::next(it);
    }
    jobs_[job->id] = job;
    save(*job);
  }
  try {
    pool_.submit_job([this, job, cloud, params] {
      {
        std::lock_guard lock(mutex_);
        if (job->state == JobState::Queued) {
          job->state = JobState::Running;
          job->stage = "starting";
        }
        save(*job);
      }
      JobProgress progress(mutex_, job->stage, job->progress);
      json result, error;
      JobState state = JobState::Cancelled;  // an outcome, not an exception
      try {
        if (!job->cancel.cancelled()) {
          const ImportResult r = import_cloud(cloud.string(), params, &progress, &job->cancel);
          if (r.status != ImportStatus::Cancelled && !job->cancel.cancelled()) {
            const MapInfo info = store_.commit(job->map, r.grid, "cloud");
            result = {{"map", to_json(info)}, {"report", codec::to_json(r.report)}};
            state = JobState::Done;
          }
        }
      } catch (...) {
        state = JobState::Failed;
        const ApiError a = current_api_error();
        error = error_json(a.code(), a.what());
      }
      if (state != JobState::Done) store_.release(job->map);
      std::error_code ec;
      fs::remove(cloud, ec);
      std::lock_guard lock(mutex_);
      job->state = state;
      job->result = std::move(result);
      job->error = std::move(error);
      if (state == JobState::Done) {
        job->progress = 1.0;
        job->stage = "done";
      }
      save(*job);
      fs::remove(cancel_request_of(job->id), ec);
    });
  } catch (...) {
    std::error_code ec;
    fs::remove(cloud, ec);
    store_.release(map_id);
    std::lock_guard lock(mutex_);
    jobs_.erase(job->id);
    fs::remove(file_of(job->id), ec);
    throw;
  }
  return job->id;
}

std::optional<json> JobRegistry::view(const std::string& id) const {
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it != jobs_.end()) return job_json(*it->second);
  }
  // Another replica's job, from its file.
  if (!is_job_id(id)) return std::nullopt;
  json file;
  try {
    file = json::parse(read_file(file_of(id).string(), 1 << 22));
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (!file.is_object() || !file.contains("state")) return std::nullopt;
  const std::string state = file.value("state", "");
  const std::string writer = file.value("writer", "");
  const std::int64_t heartbeat = file.value("heartbeat", std::int64_t{0});
  if (!finished_in_file(state) && (writer_gone(writer) || unix_now() - heartbeat > kLostAfter.count())) {
    // Its replica is gone: the job failed, and what it had half written goes too.
    std::error_code ec;
    if (const std::string upload = file.value("upload", ""); !upload.empty() && fs::path(upload).parent_path() == store_.incoming_dir()) {
      fs::remove(upload, ec);
    }
    fs::remove(cancel_request_of(id), ec);
    file["state"] = "failed";
    file["stage"] = "failed";
    file["error"] = error_json("replica_lost", "replica lost: the server running this job stopped before it ended");
    try {
      write_file_atomically(file_of(id).string(), file.dump());
    } catch (const std::exception&) {
    }
  }
  for (const char* internal : {"writer", "heartbeat", "upload"}) file.erase(internal);
  return file;
}

bool JobRegistry::cancel(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it != jobs_.end()) {
      it->second->cancel.cancel();
      return true;
    }
  }
  const std::optional<json> other = view(id);  // another replica's, or a lost one (now failed)
  if (!other) return false;
  if (!finished_in_file(other->value("state", ""))) {
    try {
      write_file_atomically(cancel_request_of(id).string(), "");
    } catch (const std::exception& e) {
      throw ApiError(500, "io_error", std::string("cannot ask the job's replica to cancel it: ") + e.what());
    }
  }
  return true;
}

void JobRegistry::cancel_all() {
  std::lock_guard lock(mutex_);
  for (auto& [id, job] : jobs_) job->cancel.cancel();
}

std::size_t JobRegistry::running() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, job] : jobs_) n += !finished(job->state);
  return n;
}

}  // namespace drift::app
