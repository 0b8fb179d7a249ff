// The routes that run the engine: plan, fits, simulate, demonstration, and the recorded runs.
#include <nlohmann/json.hpp>

#include <chrono>
#include <optional>
#include <string_view>

#include "engine/core/file_io.hpp"
#include "engine/nav/simulation.hpp"
#include "server/app/api_error.hpp"
#include "server/app/planner_cache.hpp"
#include "server/codec/engine_json.hpp"
#include "server/codec/json_text.hpp"
#include "server/codec/points_json.hpp"
#include "server/codec/request_json.hpp"
#include "server/codec/robot_json.hpp"
#include "server/codec/sim_json.hpp"
#include "server/foxglove/simulation_recording.hpp"
#include "server/http/rest_api.hpp"
#include "server/http/rest_support.hpp"

namespace drift::http {

using app::ApiError;
using codec::json_text;
using nlohmann::json;

namespace {

// A request's engine work, on a worker, its errors the reply: the map is looked up first (a
// 404 before anything is queued), then `work` runs with the decoded request.
template <class Request, class Work>
void on_a_worker(app::MapStore& store, app::WorkerPool& pool, const Request& r, const Reply& reply, Work work) {
  store.info(r.map);
  pool.submit_job([r, reply, work] { guarded(reply, [&] { work(r); }); });
}

}  // namespace

void RestApi::plan(const ApiRequest& req, const RouteParams&, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::PlanRequest request = codec::plan_request_from(codec::JsonReader(body, ""), config_.budget);
  on_a_worker(store_, pool_, request, reply, [this, reply](const codec::PlanRequest& pr) {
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
}

void RestApi::fits(const ApiRequest& req, const RouteParams&, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::FitsRequest request = codec::fits_request_from(codec::JsonReader(body, ""));
  on_a_worker(store_, pool_, request, reply, [this, reply](const codec::FitsRequest& fr) {
    const auto map = store_.planning_map(fr.map, PlanningMapParams::for_robot(fr.robot));
    reply(json_response(200, json_text(codec::fits_json(map->checker(), fr.robot, fr.pose, fr.has_heading))));
  });
}

void RestApi::simulate(const ApiRequest& req, const RouteParams&, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::SimulateRequest request = codec::simulate_request_from(codec::JsonReader(body, ""), config_.budget);
  on_a_worker(store_, pool_, request, reply, [this, reply](const codec::SimulateRequest& sr) {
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
                {"path", codec::points_json(sim.global_path())},
                {"path_version", sim.path_version()}};
    if (sr.frames) out["frames"] = std::move(frames);
    if (recording) {
      runs_.save(run_id, recording->finish(), ".mcap");
      out["run"] = run_id;
      out["mcap"] = "/api/v1/runs/" + run_id + ".mcap";
    }
    reply(json_response(200, json_text(out)));
  });
}

void RestApi::demonstration(const ApiRequest& req, const RouteParams&, const Reply& reply) {
  const json body = parse_body(req.body, config_.json);
  const codec::DemonstrationRequest request = codec::demonstration_request_from(codec::JsonReader(body, ""));
  on_a_worker(store_, pool_, request, reply, [this, reply](const codec::DemonstrationRequest& dr) {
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
    json out = {{"route", codec::points_json(route)}, {"obstacles", codec::obstacles_json(placed.statics, placed.moving, placed.agents)}};
    reply(json_response(200, json_text(out)));
  });
}

void RestApi::recorded_run(const ApiRequest&, const RouteParams& params, const Reply& reply) {
  const std::string& file = params.at(0);
  constexpr std::string_view kSuffix = ".mcap";
  if (file.size() <= kSuffix.size() || !file.ends_with(kSuffix))
    throw ApiError(404, "not_found", "runs are served as /api/v1/runs/{id}.mcap");
  const std::string id = file.substr(0, file.size() - kSuffix.size());
  ApiResponse r;
  r.content_type = "application/octet-stream";
  r.body = read_file(runs_.path(id, ".mcap").string(), config_.max_upload_bytes);
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"drift-run-" + id + ".mcap\"");
  reply(std::move(r));
}

}  // namespace drift::http
