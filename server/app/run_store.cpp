#include "server/app/run_store.hpp"

#include <algorithm>
#include <vector>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "server/app/api_error.hpp"
#include "server/app/random_id.hpp"

namespace drift::app {

namespace fs = std::filesystem;

namespace {

bool is_run_id(const std::string& id) { return is_hex_id(id); }

}  // namespace

RunStore::RunStore(fs::path dir, std::size_t keep) : dir_(std::move(dir)), keep_(std::max<std::size_t>(keep, 1)) {}

std::string RunStore::new_id() { return random_hex_id(); }

void RunStore::save(const std::string& id, const std::string& bytes, const std::string& extension) {
  if (!is_run_id(id)) throw EngineError(ErrorCode::InvalidArgument, "not a run id: " + id.substr(0, 64));
  std::lock_guard lock(mutex_);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw EngineError(ErrorCode::IoError, "cannot create " + dir_.string() + ": " + ec.message());
  write_file_atomically((dir_ / (id + extension)).string(), bytes);
  drop_oldest();
}

fs::path RunStore::path(const std::string& id, const std::string& extension) const {
  if (!is_run_id(id)) throw ApiError(404, "not_found", "no run '" + id.substr(0, 64) + "' (run ids are 16 hex digits)");
  fs::path p = dir_ / (id + extension);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) throw ApiError(404, "not_found", "no run '" + id + "' (recordings are kept for the newest runs only)");
  return p;
}

void RunStore::drop_oldest() {
  std::vector<std::pair<fs::file_time_type, fs::path>> runs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file(ec) || !is_run_id(name.substr(0, name.find('.')))) continue;
    runs.emplace_back(e.last_write_time(ec), e.path());
  }
  if (runs.size() <= keep_) return;
  std::sort(runs.begin(), runs.end());
  for (std::size_t i = 0; i + keep_ < runs.size(); ++i) fs::remove(runs[i].second, ec);
}

}  // namespace drift::app
