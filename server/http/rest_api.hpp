#pragma once
// RestApi: the routes under /api/v1 and /metrics, and the static page, as plain functions
// of a decoded request: no sockets here (http_session.cpp does those), so every route can
// be tested and fuzzed directly. Engine work goes to the worker pool; the reply callback
// is called exactly once, perhaps from a worker thread.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "server/app/job_registry.hpp"
#include "server/app/map_store.hpp"
#include "server/app/run_store.hpp"
#include "server/app/serve_config.hpp"
#include "server/app/server_metrics.hpp"
#include "server/app/worker_pool.hpp"
#include "server/http/http_target.hpp"

namespace drift::http {

struct ApiRequest {
  std::string method;  // "GET", "POST", ...
  HttpTarget target;
  std::string body;
  std::filesystem::path upload;  // POST /api/v1/maps: the body as streamed to disk
  std::uint64_t upload_bytes = 0;
  std::string if_none_match;
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

using Reply = std::function<void(ApiResponse)>;

class RestApi;
// The {...} parts of a route's pattern, in order.
using RouteParams = std::vector<std::string>;
using RouteHandler = void (RestApi::*)(const ApiRequest&, const RouteParams&, const Reply&);

// A route of the API: what the router serves, with which handler, and what the OpenAPI
// document lists (rest_routes.cpp: the one table).
struct RouteSpec {
  const char* method;
  const char* pattern;  // "/api/v1/maps/{id}"
  const char* summary;
  RouteHandler handler;
};
const std::vector<RouteSpec>& api_routes();
std::string openapi_document();

// The pattern a request matches ("/api/v1/maps/{id}"), "static" or "unknown": for logs and
// metrics, so raw ids never become label values.
std::string route_pattern(const std::string& method, const HttpTarget& target);
// Whether the request's body is streamed to disk instead of held in memory.
bool is_upload(const std::string& method, const HttpTarget& target);

ApiResponse json_response(int status, const std::string& body);
ApiResponse error_response(int status, const std::string& code, const std::string& message);

class RestApi {
 public:
  RestApi(const app::ServeConfig& config, app::MapStore& store, app::JobRegistry& jobs, app::WorkerPool& pool,
          app::ServerMetrics& metrics, std::function<std::size_t()> sessions,
          std::function<bool()> draining = [] { return false; });

  void handle(ApiRequest request, const Reply& reply);

 private:
  friend const std::vector<RouteSpec>& api_routes();
  // The handlers, one group per file: service_routes.cpp, map_routes.cpp, run_routes.cpp.
  void health(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void openapi(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void prometheus(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void job(const ApiRequest& r, const RouteParams& p, const Reply& reply);  // GET and DELETE
  void websocket_only(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void list_maps(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void upload_map(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void map_info(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void delete_map(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void map_image(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void map_grid(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  // GET /api/v1/maps/{id}/tiles/{z}/{x}/{y}.png, with an ETag per map version and tile.
  void map_tile(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void map_graph(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void plan(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void simulate(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void fits(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void demonstration(const ApiRequest& r, const RouteParams& p, const Reply& reply);
  void recorded_run(const ApiRequest& r, const RouteParams& p, const Reply& reply);

  const app::ServeConfig& config_;
  app::MapStore& store_;
  app::JobRegistry& jobs_;
  app::WorkerPool& pool_;
  app::ServerMetrics& metrics_;
  std::function<std::size_t()> sessions_;
  std::function<bool()> draining_;  // shutting down: health says so (503) to the load balancer
  app::RunStore runs_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace drift::http
