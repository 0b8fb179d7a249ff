#include "server/http/rest_api.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <nlohmann/json.hpp>
#include <string_view>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/core/number_text.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/nav/simulation.hpp"
#include "server/app/api_error.hpp"
#include "server/app/map_json.hpp"
#include "server/app/planner_cache.hpp"
#include "server/codec/bounded_json.hpp"
#include "server/codec/engine_json.hpp"
#include "server/codec/graph_json.hpp"
#include "server/codec/grid_bytes.hpp"
#include "server/codec/json_text.hpp"
#include "server/codec/request_json.hpp"
#include "server/codec/robot_json.hpp"
#include "server/codec/sim_json.hpp"
#include "server/foxglove/simulation_recording.hpp"
#include "server/http/static_files.hpp"

namespace drift::http {

namespace fs = std::filesystem;
using app::ApiError;
using nlohmann::json;

ApiResponse json_response(int status, const std::string& body) {
  ApiResponse r;
  r.status = status;
  r.body = body;
  return r;
}

ApiResponse error_response(int status, const std::string& code, const std::string& message) {
  return json_response(status, codec::error_json(code, message));
}

namespace {

using codec::json_text;

bool is_api(const HttpTarget& t) { return t.segments.size() >= 2 && t.segments[0] == "api" && t.segments[1] == "v1"; }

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

// The handler's outcome as one reply; every error a handler throws becomes its JSON body.
template <class Fn>
void guarded(const Reply& reply, Fn fn) {
  try {
    fn();
  } catch (...) {
    const ApiError a = app::current_api_error();
    reply(error_response(a.status(), a.code(), a.what()));
  }
}

json parse_body(const std::string& body, const codec::JsonLimits& limits) {
  const json j = codec::parse_bounded_json(body, limits);
  if (!j.is_object()) throw EngineError(ErrorCode::InvalidArgument, "body: must be a JSON object");
  return j;
}

double query_number(const HttpTarget& t, const char* key, double fallback, double lo, double hi) {
  const auto v = t.param(key);
  if (!v) return fallback;
  const std::optional<double> d = parse_number(*v);
  if (!d || *d < lo || *d > hi) {
    throw ApiError(400, "invalid_argument", std::string("query parameter '") + key + "' must be a number in [" +
                                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return *d;
}

}  // namespace

std::string route_pattern(const std::string& method, const HttpTarget& t) {
  for (const RouteSpec& r : api_routes()) {
    if (matches(r.pattern, t, nullptr) && method == r.method) return r.pattern;
  }
  for (const RouteSpec& r : api_routes()) {
    if (matches(r.pattern, t, nullptr)) return r.pattern;
  }
  if (!is_api(t) && !(t.segments.size() == 1 && t.segments[0] == "metrics")) return "static";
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

ApiResponse RestApi::health() const {
  const double uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  // 503 while draining, so a load balancer stops sending here; the server listens only
  // once its maps are loaded, so there is no "starting" to report.
  const bool draining = draining_();
  return json_response(draining ? 503 : 200, json_text({{"status", draining ? "draining" : "ok"},
                                      {"uptime_s", uptime},
                                      {"maps", store_.list().size()},
                                      {"jobs_waiting", pool_.jobs_waiting()},
                                      {"jobs_limit", pool_.max_jobs()},
                                      {"sessions", sessions_()}}));
}

void RestApi::handle(ApiRequest req, const Reply& reply) {
  guarded(reply, [&] {
    const HttpTarget& t = req.target;
    const std::string& m = req.method;
    std::string id;
    if (t.segments.size() == 1 && t.segments[0] == "metrics") {
      if (m != "GET") throw ApiError(405, "method_not_allowed", "/metrics takes GET");
      app::ServerMetrics::Gauges g;
      g.jobs_waiting = pool_.jobs_waiting();
      g.jobs_limit = pool_.max_jobs();
      g.import_jobs = jobs_.running();
      g.sessions = sessions_();
      g.maps = store_.list().size();
      ApiResponse r;
      r.content_type = "text/plain; version=0.0.4";
      r.body = metrics_.render(g);
      return reply(std::move(r));
    }
    if (!is_api(t)) {
      if (m != "GET" && m != "HEAD") throw ApiError(405, "method_not_allowed", "static files take GET");
      return reply(serve_static(config_.web_dir, t, req.if_none_match));
    }
    // Which route, and is it the method that is wrong?
    const RouteSpec* route = nullptr;
    std::string allowed;
    std::vector<std::string> params;
    for (const RouteSpec& r : api_routes()) {
      params.clear();
      if (!matches(r.pattern, t, &params)) continue;
      if (m == r.method) {
        route = &r;
        break;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(r.method);
    }
    if (!route) {
      if (!allowed.empty()) {
        ApiResponse r = error_response(405, "method_not_allowed", t.path + " takes " + allowed);
        r.headers.emplace_back("Allow", allowed);
        return reply(std::move(r));
      }
      throw ApiError(404, "not_found", "no route " + t.path.substr(0, 200));
    }
    const std::string p = route->pattern;
    if (!params.empty()) id = params.front();
    if (p == "/api/v1/health") return reply(health());
    if (p == "/api/v1/openapi.json") return reply(json_response(200, openapi_document()));
    if (p == "/api/v1/maps" && m == "GET") {
      json maps = json::array();
      for (const app::MapInfo& info : store_.list()) maps.push_back(app::to_json(info));
      return reply(json_response(200, json_text({{"maps", maps}})));
    }
    if (p == "/api/v1/maps" && m == "POST") return reply(upload_map(req));
    if (p == "/api/v1/maps/{id}" && m == "GET") return reply(json_response(200, json_text(app::to_json(store_.info(id)))));
    if (p == "/api/v1/maps/{id}" && m == "DELETE") {
      store_.remove(id);
      return reply(json_response(200, json_text({{"deleted", id}})));
    }
    if (p == "/api/v1/maps/{id}/image") {
      ApiResponse r;
      r.content_type = "image/png";
      r.body = ros_map_image_bytes(store_.default_planning_map(id)->grid(), ".png");
      return reply(std::move(r));
    }
    if (p == "/api/v1/maps/{id}/grid") return reply(map_grid(id, t));
    if (p == "/api/v1/maps/{id}/tiles/{z}/{x}/{y}.png") return map_tile(id, params, req.if_none_match, reply);
    if (p == "/api/v1/maps/{id}/graph") {
      store_.require_ready(id);  // a 404 or 409 now, not from a worker
      pool_.submit_job([this, id, reply] {
        guarded(reply, [&] { reply(json_response(200, json_text(codec::to_json(*store_.roadway_graph(id), {})))); });
      });
      return;
    }
    if (p == "/api/v1/jobs/{id}") {
      if (m == "DELETE" && !jobs_.cancel(id)) throw ApiError(404, "not_found", "no job '" + id.substr(0, 64) + "'");
      const auto view = jobs_.view(id);
      if (!view) throw ApiError(404, "not_found", "no job '" + id.substr(0, 64) + "'");
      return reply(json_response(200, json_text(*view)));
    }
    if (p == "/api/v1/plan") return plan(req, reply);
    if (p == "/api/v1/simulate") return simulate(req, reply);
    if (p == "/api/v1/fits") return fits(req, reply);
    if (p == "/api/v1/demonstration") return demonstration(req, reply);
    if (p == "/api/v1/runs/{id}.mcap") return reply(recorded_run(id));
    if (p == "/api/v1/ws" || p == "/api/v1/foxglove")
      throw ApiError(426, "upgrade_required", p + " is a WebSocket: send an Upgrade request");
    throw ApiError(404, "not_found", "no route " + t.path.substr(0, 200));
  });
}

ApiResponse RestApi::map_grid(const std::string& id, const HttpTarget& t) {
  const std::string format = t.param("format").value_or("yaml");
  const auto map = store_.default_planning_map(id);
  const OccupancyGrid& g = map->grid();
  ApiResponse r;
  if (format == "yaml") {
    r.content_type = "application/yaml";
    r.body = ros_map_yaml(ros_map_info_of(g, id + ".png"));
    return r;
  }
  if (format != "binary" && format != "width")
    throw ApiError(400, "invalid_argument", "format must be yaml, binary or width");
  // "DGRD" (the cells) or "DWID" (the roadway width), u32 version 1, u32 width, u32 height,
  // f64 resolution, f64 origin x, f64 origin y, then one byte a cell (codec/grid_bytes.hpp).
  const bool width = format == "width";
  r.content_type = "application/octet-stream";
  const std::uint32_t head[3] = {1u, static_cast<std::uint32_t>(g.width()), static_cast<std::uint32_t>(g.height())};
  const double geo[3] = {g.resolution(), g.origin().x, g.origin().y};
  r.body.resize(4 + sizeof head + sizeof geo);
  std::memcpy(r.body.data(), width ? "DWID" : "DGRD", 4);
  std::memcpy(r.body.data() + 4, head, sizeof head);
  std::memcpy(r.body.data() + 16, geo, sizeof geo);
  r.body += codec::grid_layer_bytes(*map, width ? codec::GridLayer::Width : codec::GridLayer::Cells);
  return r;
}

void RestApi::map_tile(const std::string& id, const std::vector<std::string>& params, const std::string& if_none_match,
                       const Reply& reply) {
  // params: id, z, x, "y.png".
  constexpr std::string_view kSuffix = ".png";
  const std::string& last = params.at(3);
  if (!last.ends_with(kSuffix)) throw ApiError(404, "not_found", "tiles are served as /api/v1/maps/{id}/tiles/{z}/{x}/{y}.png");
  int zxy[3] = {0, 0, 0};
  const std::string_view texts[3] = {params.at(1), params.at(2), std::string_view(last).substr(0, last.size() - kSuffix.size())};
  for (int i = 0; i < 3; ++i) {
    const auto v = parse_integer(texts[i]);
    if (!v || *v < 0 || *v > 1'000'000)
      throw ApiError(400, "invalid_argument", "tile z, x and y must be whole numbers from 0, not '" + std::string(texts[i].substr(0, 32)) + "'");
    zxy[i] = static_cast<int>(*v);
  }
  store_.require_ready(id);  // a 404 or 409 now, not from a worker
  // A job: the first tile of a map builds its pyramid.
  pool_.submit_job([this, id, zxy, if_none_match, reply] {
    guarded(reply, [&] {
      const auto tiles = store_.tiles(id);
      const auto [z, x, y] = zxy;
      // The image's content and the tile: a map made again under its id with other cells
      // gets other ETags.
      std::string etag = "\"";
      etag.append(std::to_string(tiles->fingerprint())).append("-").append(std::to_string(z)).append("-")
          .append(std::to_string(x)).append("-").append(std::to_string(y)).append("\"");
      ApiResponse r;
      if (if_none_match == etag && tiles->has_tile(z, x, y)) {
        r.status = 304;
      } else {
        r.body = tiles->tile_png(z, x, y);  // NotFound (404) outside the pyramid
        r.content_type = "image/png";
      }
      r.headers.emplace_back("ETag", etag);
      r.headers.emplace_back("Cache-Control", "no-cache");  // revalidated: a 304 while the map is the same
      reply(std::move(r));
    });
  });
}

ApiResponse RestApi::recorded_run(const std::string& file) const {
  constexpr std::string_view kSuffix = ".mcap";
  if (file.size() <= kSuffix.size() || !file.ends_with(kSuffix))
    throw ApiError(404, "not_found", "runs are served as /api/v1/runs/{id}.mcap");
  const std::string id = file.substr(0, file.size() - kSuffix.size());
  ApiResponse r;
  r.content_type = "application/octet-stream";
  r.body = read_file(runs_.path(id, ".mcap").string(), config_.max_upload_bytes);
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"drift-run-" + id + ".mcap\"");
  return r;
}

ApiResponse RestApi::upload_map(const ApiRequest& req) {
  // The upload file is ours from here: it becomes the map or it goes, whatever is refused
  // (a start-up clean-up no longer sweeps it: it may be a live replica's).
  struct Cleanup {
    fs::path path;
    ~Cleanup() {
      std::error_code ec;
      if (!path.empty()) fs::remove(path, ec);
    }
  } cleanup{req.upload};
  const HttpTarget& t = req.target;
  const auto name = t.param("name");
  const auto format = t.param("format");
  if (!name) throw ApiError(400, "invalid_argument", "query parameter 'name' (the new map's id) is required");
  if (!format) throw ApiError(400, "invalid_argument", "query parameter 'format' (png, pgm, pcd or ply) is required");
  if (*format != "png" && *format != "pgm" && *format != "pcd" && *format != "ply") {
    throw ApiError(400, "invalid_argument", "format must be png or pgm (a ROS map image) or pcd or ply (a cloud)");
  }
  if (req.upload.empty() || req.upload_bytes == 0) throw ApiError(400, "invalid_argument", "the upload is empty");
  store_.reserve(*name);
  try {
    if (*format == "pcd" || *format == "ply") {
      ImportParams params;
      params.resolution = query_number(t, "resolution", params.resolution, 0.01, 10.0);
      params.voxel = params.resolution;
      if (const auto up = t.param("up")) params.up = *up;
      params.level = static_cast<int>(query_number(t, "level", -1, -1, 1000));
      if (params.level != query_number(t, "level", -1, -1, 1000)) throw ApiError(400, "invalid_argument", "level must be a whole number");
      params.max_slope = query_number(t, "max_slope", params.max_slope, 1.0, 45.0);
      params.max_step = query_number(t, "max_step", params.max_step, 0.0, 2.0);
      params.level_floor = query_number(t, "level_floor", 1.0, 0.0, 1.0) != 0.0;
      params.validate();
      // The importer reads by extension.
      const fs::path cloud = fs::path(req.upload).replace_extension("." + *format);
      fs::rename(req.upload, cloud);
      cleanup.path.clear();
      const std::string job = jobs_.start_import(*name, cloud, params);
      ApiResponse r = json_response(202, json_text({{"job", *jobs_.view(job)}}));
      r.headers.emplace_back("Location", "/api/v1/jobs/" + job);
      return r;
    }
    RosMapInfo info;
    if (const auto yaml = t.param("yaml")) {
      info = parse_ros_map_yaml(*yaml);
    } else {
      info.resolution = query_number(t, "resolution", 0.0, 1e-4, 1e3);
      if (info.resolution == 0.0) {
        throw ApiError(400, "invalid_argument", "a ROS map needs 'yaml' (the YAML text) or 'resolution' in the query");
      }
      info.origin[0] = query_number(t, "origin_x", 0.0, -1e6, 1e6);
      info.origin[1] = query_number(t, "origin_y", 0.0, -1e6, 1e6);
      info.negate = query_number(t, "negate", 0.0, 0.0, 1.0) != 0.0;
    }
    // The image goes through the engine's reader, which checks everything.
    const fs::path image = fs::path(req.upload).replace_extension("." + *format);
    fs::rename(req.upload, image);
    cleanup.path = image;
    const OccupancyGrid grid = read_ros_map_image(image.string(), info);
    const app::MapInfo stored = store_.commit(*name, grid, "upload");
    ApiResponse r = json_response(201, json_text({{"map", app::to_json(stored)}}));
    r.headers.emplace_back("Location", "/api/v1/maps/" + *name);
    return r;
  } catch (...) {
    store_.release(*name);
    throw;
  }
}

void RestApi::plan(const ApiRequest& req, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::PlanRequest pr = codec::plan_request_from(codec::JsonReader(body, ""), config_.budget);
  store_.info(pr.map);  // a 404 now, not from a worker
  pool_.submit_job([this, pr, reply] {
    guarded(reply, [&] {
      const PlanningMapParams mp = PlanningMapParams::for_robot(pr.robot);
      const auto map = store_.planning_map(pr.map, mp);
      const auto t0 = std::chrono::steady_clock::now();
      const Route route = app::plan_request(store_, map, pr);
      const double engine_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const int status = app::http_status_of(route.search.status);
      ApiResponse out = status != 200 ? error_response(status, to_string(route.search.status),
                                                       app::search_status_message(route.search, pr.options.search, mp))
                                      : json_response(200, codec::plan_result_text(route, pr.options.search, mp));
      const double encode_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() - engine_ms;
      // Server-Timing lets a client tell engine time from the server's own overhead.
      out.headers.emplace_back("Server-Timing",
                               "engine;dur=" + std::to_string(engine_ms) + ", encode;dur=" + std::to_string(encode_ms));
      reply(std::move(out));
    });
  });
}

void RestApi::fits(const ApiRequest& req, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::FitsRequest fr = codec::fits_request_from(codec::JsonReader(body, ""));
  store_.info(fr.map);
  pool_.submit_job([this, fr, reply] {
    guarded(reply, [&] {
      const auto map = store_.planning_map(fr.map, PlanningMapParams::for_robot(fr.robot));
      reply(json_response(200, json_text(codec::fits_json(map->checker(), fr.robot, fr.pose, fr.has_heading))));
    });
  });
}

void RestApi::simulate(const ApiRequest& req, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::SimulateRequest sr = codec::simulate_request_from(codec::JsonReader(body, ""), config_.budget);
  store_.info(sr.map);
  pool_.submit_job([this, sr, reply] {
    guarded(reply, [&] {
      const auto map = store_.planning_map(sr.map, PlanningMapParams::for_robot(sr.params.robot));
      Simulation sim(*map, sr.scenario, sr.params);
      json frames = json::array();
      // A recording: the topics a live session streams, in an MCAP file served afterwards.
      const std::string run_id = sr.record_mcap ? app::RunStore::new_id() : "";
      std::optional<foxglove::SimulationRecording> recording;
      if (sr.record_mcap) recording.emplace(run_id, *map, sr.params.robot, sim, sr.candidates);
      do {
        const Frame f = sim.step();
        if (sr.frames) frames.push_back(codec::to_json(f, sr.candidates));
        if (recording) recording->frame(f);
      } while (!sim.done());
      json out = {{"metrics", codec::to_json(sim.metrics())},
                  {"path", json::array()},
                  {"path_version", sim.path_version()}};
      for (const Point2& q : sim.global_path()) out["path"].push_back({q.x, q.y});
      if (sr.frames) out["frames"] = std::move(frames);
      if (recording) {
        runs_.save(run_id, recording->finish(), ".mcap");
        out["run"] = run_id;
        out["mcap"] = "/api/v1/runs/" + run_id + ".mcap";
      }
      reply(json_response(200, json_text(out)));
    });
  });
}

void RestApi::demonstration(const ApiRequest& req, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::DemonstrationRequest dr = codec::demonstration_request_from(codec::JsonReader(body, ""));
  store_.info(dr.map);
  pool_.submit_job([this, dr, reply] {
    guarded(reply, [&] {
      const auto map = store_.planning_map(dr.map, PlanningMapParams::for_robot(dr.robot));
      SimulationParams params;
      params.robot = dr.robot;
      params.search.max_expansions = config_.budget.max_expansions;
      params.search.max_time_ms = config_.budget.max_time_ms;
      if (!map->checker().fits(dr.scenario.start, dr.robot.margin)) {
        throw ApiError(400, "invalid_argument", "start: the robot's footprint does not fit there, keeping its margin");
      }
      const std::vector<Point2> route = Simulation::plan_global_route(*map, dr.scenario, params);
      if (route.empty()) throw ApiError(422, "no_path", "no route from the start to the goal to place the demonstration on");
      const Scenario placed = demonstration_scenario(*map, route, dr.kind);
      json out = {{"route", json::array()}, {"obstacles", codec::obstacles_json(placed.statics, placed.moving, placed.agents)}};
      for (const Point2& q : route) out["route"].push_back({q.x, q.y});
      reply(json_response(200, json_text(out)));
    });
  });
}

}  // namespace drift::http
