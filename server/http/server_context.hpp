#pragma once
// What every connection of one server shares: the configuration, the stores, the worker
// pool, the metrics, and the list of live connections a shutdown closes.
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "server/app/job_registry.hpp"
#include "server/app/map_store.hpp"
#include "server/app/serve_config.hpp"
#include "server/app/server_metrics.hpp"
#include "server/app/worker_pool.hpp"
#include "server/foxglove/foxglove_hub.hpp"
#include "server/http/rest_api.hpp"

namespace drift::http {

// A connection that a shutdown can ask to finish: it completes what it is doing and closes.
class Connection {
 public:
  virtual ~Connection() = default;
  virtual void shutdown() = 0;
};

class ConnectionList {
 public:
  void add(const std::shared_ptr<Connection>& c) {
    std::lock_guard lock(mutex_);
    std::erase_if(items_, [](const std::weak_ptr<Connection>& w) { return w.expired(); });
    items_.push_back(c);
  }
  std::vector<std::shared_ptr<Connection>> live() {
    std::lock_guard lock(mutex_);
    std::vector<std::shared_ptr<Connection>> out;
    for (auto& w : items_) {
      if (auto c = w.lock()) out.push_back(std::move(c));
    }
    return out;
  }

 private:
  std::mutex mutex_;
  std::vector<std::weak_ptr<Connection>> items_;
};

struct ServerContext {
  const app::ServeConfig& config;
  app::MapStore& store;
  app::WorkerPool& pool;
  app::JobRegistry& jobs;
  app::ServerMetrics& metrics;
  RestApi& api;
  ConnectionList& connections;
  std::atomic<std::size_t>& ws_sessions;
  std::atomic<bool>& stopping;
  foxglove::FoxgloveHub& foxglove;  // live runs as Foxglove channels
};

// One structured log line (JSON) on stderr; never a query string, which may hold a token.
void log_line(const ServerContext& ctx, const std::string& method, const std::string& path, int status,
              std::size_t bytes, double ms, const char* extra = nullptr);

}  // namespace drift::http
