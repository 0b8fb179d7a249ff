// The service's routes: health, the OpenAPI document, Prometheus metrics, import jobs, and
// the WebSocket paths asked for without an upgrade.
#include <nlohmann/json.hpp>

#include "server/app/api_error.hpp"
#include "server/codec/json_text.hpp"
#include "server/http/rest_api.hpp"
#include "server/http/rest_support.hpp"

namespace drift::http {

using app::ApiError;
using codec::json_text;

void RestApi::health(const ApiRequest&, const RouteParams&, const Reply& reply) {
  const double uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  // 503 while draining, so a load balancer stops sending here; the server listens only
  // once its maps are loaded, so there is no "starting" to report.
  const bool draining = draining_();
  reply(json_response(draining ? 503 : 200, json_text({{"status", draining ? "draining" : "ok"},
                                      {"uptime_s", uptime},
                                      {"maps", store_.list().size()},
                                      {"jobs_waiting", pool_.jobs_waiting()},
                                      {"jobs_limit", pool_.max_jobs()},
                                      {"sessions", sessions_()}})));
}

void RestApi::openapi(const ApiRequest&, const RouteParams&, const Reply& reply) { reply(json_response(200, openapi_document())); }

void RestApi::prometheus(const ApiRequest&, const RouteParams&, const Reply& reply) {
  app::ServerMetrics::Gauges g;
  g.jobs_waiting = pool_.jobs_waiting();
  g.jobs_limit = pool_.max_jobs();
  g.import_jobs = jobs_.running();
  g.sessions = sessions_();
  g.maps = store_.list().size();
  ApiResponse r;
  r.content_type = "text/plain; version=0.0.4";
  r.body = metrics_.render(g);
  reply(std::move(r));
}

void RestApi::job(const ApiRequest& req, const RouteParams& params, const Reply& reply) {
  const std::string& id = params.at(0);
  if (req.method == "DELETE" && !jobs_.cancel(id)) throw ApiError(404, "not_found", "no job '" + id.substr(0, 64) + "'");
  const auto view = jobs_.view(id);
  if (!view) throw ApiError(404, "not_found", "no job '" + id.substr(0, 64) + "'");
  reply(json_response(200, json_text(*view)));
}

void RestApi::websocket_only(const ApiRequest& req, const RouteParams&, const Reply&) {
  throw ApiError(426, "upgrade_required", req.target.path.substr(0, 200) + " is a WebSocket: send an Upgrade request");
}

}  // namespace drift::http
