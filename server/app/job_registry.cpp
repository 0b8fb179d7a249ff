#include "server/app/job_registry.hpp"

#include "engine/cloud/cloud_import.hpp"
#include "engine/core/engine_error.hpp"
#include "server/app/api_error.hpp"
#include "server/app/map_json.hpp"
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

}  // namespace

JobRegistry::~JobRegistry() { cancel_all(); }

std::string JobRegistry::start_import(const std::string& map_id, const fs::path& cloud, const ImportParams& params) {
  auto job = std::make_shared<Job>();
  job->id = "job-" + std::to_string(next_.fetch_add(1));
  job->kind = "import";
  job->map = map_id;
  {
    std::lock_guard lock(mutex_);
    // Forget the oldest finished jobs first.
    for (auto it = jobs_.begin(); jobs_.size() >= kKeptJobs && it != jobs_.end();) {
      const std::string& s = it->second->state;
      it = (s == "done" || s == "failed" || s == "cancelled") ? jobs_.erase(it) : std::next(it);
    }
    jobs_[job->id] = job;
  }
  try {
    pool_.submit_job([this, job, cloud, params] {
      {
        std::lock_guard lock(mutex_);
        if (job->state == "queued") {
          job->state = "running";
          job->stage = "starting";
        }
      }
      JobProgress progress(mutex_, job->stage, job->progress);
      json result, error;
      std::string state = "done";
      try {
        if (job->cancel.cancelled()) throw ImportStatus::Cancelled;
        const ImportResult r = import_cloud(cloud.string(), params, &progress, &job->cancel);
        if (r.status == ImportStatus::Cancelled || job->cancel.cancelled()) throw ImportStatus::Cancelled;
        const MapInfo info = store_.commit(job->map, r.grid, "cloud");
        result = {{"map", to_json(info)}, {"report", codec::to_json(r.report)}};
      } catch (ImportStatus) {
        state = "cancelled";
      } catch (const EngineError& e) {
        state = "failed";
        const ApiError a = api_error_from(e);
        error = error_json(a.code(), a.what());
      } catch (const ApiError& e) {
        state = "failed";
        error = error_json(e.code(), e.what());
      } catch (const std::exception& e) {
        state = "failed";
        error = error_json("internal", e.what());
      }
      if (state != "done") store_.release(job->map);
      std::error_code ec;
      fs::remove(cloud, ec);
      std::lock_guard lock(mutex_);
      job->state = state;
      job->result = std::move(result);
      job->error = std::move(error);
      if (state == "done") {
        job->progress = 1.0;
        job->stage = "done";
      }
    });
  } catch (...) {
    std::error_code ec;
    fs::remove(cloud, ec);
    store_.release(map_id);
    std::lock_guard lock(mutex_);
    jobs_.erase(job->id);
    throw;
  }
  return job->id;
}

std::optional<json> JobRegistry::view(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  const Job& j = *it->second;
  json out = {{"id", j.id}, {"kind", j.kind}, {"map", j.map}, {"state", j.state}, {"stage", j.stage},
              {"progress", j.progress}};
  if (!j.result.is_null()) out["result"] = j.result;
  if (!j.error.is_null()) out["error"] = j.error;
  return out;
}

bool JobRegistry::cancel(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return false;
  it->second->cancel.cancel();
  return true;
}

void JobRegistry::cancel_all() {
  std::lock_guard lock(mutex_);
  for (auto& [id, job] : jobs_) job->cancel.cancel();
}

std::size_t JobRegistry::running() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, job] : jobs_) n += job->state == "running" || job->state == "queued";
  return n;
}

}  // namespace drift::app
