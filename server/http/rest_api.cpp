#include "server/http/rest_api.hpp"

#include <algorithm>
#include <string_view>

#include "server/app/api_error.hpp"
#include "server/http/rest_support.hpp"
#include "server/http/static_files.hpp"

namespace drift::http {

using app::ApiError;

namespace {

bool is_api(const HttpTarget& t) { return t.segments.size() >= 2 && t.segments[0] == "api" && t.segments[1] == "v1"; }
// What the route table serves: the API, and /metrics; everything else is a static file.
bool is_routed(const HttpTarget& t) { return is_api(t) || (t.segments.size() == 1 && t.segments[0] == "metrics"); }

// Matches "/api/v1/maps/{id}" against the segments; fills the {...} parts in order.
// Walks the pattern's segments in place: no allocation per route per request.
bool matches(std::string_view pattern, const HttpTarget& t, std::vector<std::string>* params) {
  std::size_t i = 0;
  while (!pattern.empty()) {
    if (pattern.front() == '/') {
      pattern.remove_prefix(1);
      continue;
    }
    const std::size_t end = std::min(pattern.find('/'), pattern.size());
    const std::string_view part = pattern.substr(0, end);
    pattern.remove_prefix(end);
    if (i == t.segments.size()) return false;
    if (part.front() == '{') {
      if (params) params->push_back(t.segments[i]);
    } else if (part != t.segments[i]) {
      return false;
    }
    ++i;
  }
  return i == t.segments.size();
}

}  // namespace

std::string route_pattern(const std::string& method, const HttpTarget& t) {
  for (const RouteSpec& r : api_routes()) {
    if (matches(r.pattern, t, nullptr) && method == r.method) return r.pattern;
  }
  for (const RouteSpec& r : api_routes()) {
    if (matches(r.pattern, t, nullptr)) return r.pattern;
  }
  if (!is_routed(t)) return "static";
  return "unknown";
}

bool is_upload(const std::string& method, const HttpTarget& t) {
  return method == "POST" && t.segments.size() == 3 && is_api(t) && t.segments[2] == "maps";
}

RestApi::RestApi(const app::ServeConfig& config, app::MapStore& store, app::JobRegistry& jobs, app::WorkerPool& pool,
                 app::ServerMetrics& metrics, std::function<std::size_t()> sessions, std::function<bool()> draining)
    : config_(config), store_(store), jobs_(jobs), pool_(pool), metrics_(metrics), sessions_(std::move(sessions)),
      draining_(std::move(draining)),
      runs_(std::filesystem::path(config.data_dir) / "runs") {}

void RestApi::handle(ApiRequest req, const Reply& reply) {
  guarded(reply, [&] {
    const HttpTarget& t = req.target;
    const std::string& m = req.method;
    if (!is_routed(t)) {
      if (m != "GET" && m != "HEAD") throw ApiError(405, "method_not_allowed", "static files take GET");
      return reply(serve_static(config_.web_dir, t, req.if_none_match));
    }
    // Which route, and is it the method that is wrong?
    std::string allowed;
    RouteParams params;
    for (const RouteSpec& r : api_routes()) {
      params.clear();
      if (!matches(r.pattern, t, &params)) continue;
      if (m == r.method) return (this->*r.handler)(req, params, reply);
      allowed += (allowed.empty() ? "" : ", ") + std::string(r.method);
    }
    if (!allowed.empty()) {
      ApiResponse r = error_response(405, "method_not_allowed", t.path.substr(0, 200) + " takes " + allowed);
      r.headers.emplace_back("Allow", allowed);
      return reply(std::move(r));
    }
    throw ApiError(404, "not_found", "no route " + t.path.substr(0, 200));
  });
}

}  // namespace drift::http
