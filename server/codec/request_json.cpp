#include "server/codec/request_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/core/engine_error.hpp"
#include "server/codec/engine_json.hpp"
#include "server/codec/robot_json.hpp"
#include "server/codec/sim_json.hpp"

namespace drift::codec {

using nlohmann::json;

namespace {

[[noreturn]] void invalid(const std::string& message) { throw EngineError(ErrorCode::InvalidArgument, message); }

SmoothingParams smoothing_from(const JsonReader& o) {
  SmoothingParams p;
  if (o.has("smoothing")) {
    const json& v = o.value().at("smoothing");
    if (v.is_string()) {
      const std::string mode = v.get<std::string>();
      if (mode == "auto") {
        p.mode = SmoothingMode::Auto;
      } else if (mode == "off") {
        p.mode = SmoothingMode::Off;
      } else {
        invalid("options.smoothing: must be \"auto\", \"off\" or {\"k\": K, \"s\": S}, got '" + mode.substr(0, 32) + "'");
      }
    } else if (v.is_object()) {
      const JsonReader manual = o.child("smoothing");
      manual.only({"k", "s"});
      p.mode = SmoothingMode::Manual;
      // Both are required: an empty object is a mistake, not a request for some default curve.
      p.manual_degree = static_cast<int>(manual.integer("k", 1, 5));
      p.manual_s = manual.number("s", 0.0, 1e9);
    } else {
      invalid("options.smoothing: must be \"auto\", \"off\" or {\"k\": K, \"s\": S}");
    }
  }
  p.max_deviation_m = o.number_or("max_deviation", 0.0, 0.0, 100.0);
  p.validate();
  return p;
}

}  // namespace

std::string map_id_from(const JsonReader& r) { return r.string("map", 128); }

namespace {

SearchMode search_mode_from(const JsonReader& o) {
  const std::string name = o.string_or("search", "auto", 32);
  if (name == "auto") return SearchMode::Auto;
  if (name == "hierarchical") return SearchMode::Hierarchical;
  if (name == "flat") return SearchMode::Flat;
  invalid("options.search: must be auto, hierarchical or flat, got '" + name + "'");
}

}  // namespace

RouteOptions route_options_from(const JsonReader& o, const EngineBudget& budget) {
  o.only({"heuristic", "corner_rule", "width_term", "lambda", "smoothing", "max_deviation", "max_expansions",
          "max_time_ms", "search"});
  RouteOptions options;
  SearchParams& p = options.search;
  if (o.has("heuristic")) {
    const std::string name = o.string("heuristic", 32);
    const auto h = heuristic_from_string(name);
    if (!h) invalid("options.heuristic: must be euclidean, manhattan, chebyshev or octile, got '" + name + "'");
    p.heuristic = *h;
  }
  p.corner_rule = o.boolean_or("corner_rule", p.corner_rule);
  if (o.has("width_term")) {
    const std::string name = o.string("width_term", 32);
    const auto w = width_term_from_string(name);
    if (!w) invalid("options.width_term: must be off, h or g, got '" + name + "'");
    p.width_term = *w;
  }
  p.lambda = o.number_or("lambda", p.width_term == WidthTerm::Off ? 0.0 : p.lambda, 0.0, 1000.0);
  p.max_expansions = o.integer_or("max_expansions", budget.max_expansions, 1, budget.max_expansions);
  p.max_time_ms = o.number_or("max_time_ms", budget.max_time_ms, 1e-3, budget.max_time_ms);
  p.validate();
  options.smoothing = smoothing_from(o);
  return options;
}

PlanRequest plan_request_from(const JsonReader& body, const EngineBudget& budget) {
  body.only({"map", "start", "goal", "options", "robot"});
  PlanRequest r;
  r.map = map_id_from(body);
  r.start = pose_from(body, "start");
  r.start_has_heading = pose_has_heading(body, "start");
  r.goal = body.point("goal");
  if (body.has("robot")) robot_from(body.child("robot"), r.robot);
  if (body.has("options")) {
    r.options = route_options_from(body.child("options"), budget);
    r.search = search_mode_from(body.child("options"));
  } else {
    r.options = route_options_from(JsonReader(json::object(), "options"), budget);
  }
  return r;
}

bool hierarchical(SearchMode mode, std::int64_t map_cells) {
  return mode == SearchMode::Hierarchical || (mode == SearchMode::Auto && map_cells >= kHierarchicalFromCells);
}

Pose2 pose_from(const JsonReader& r, const char* key) {
  const JsonReader p = r.child(key);
  const std::size_t n = p.array_size(3);
  if (n != 2 && n != 3) invalid(p.path() + ": must be [x, y] or [x, y, theta]");
  double v[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const json& x = p.value()[i];
    if (!x.is_number() || !std::isfinite(x.get<double>()) || std::abs(x.get<double>()) > 1e6) {
      invalid(p.path() + ": must hold finite numbers of at most 1e6");
    }
    v[i] = x.get<double>();
  }
  return {v[0], v[1], v[2]};
}

bool pose_has_heading(const JsonReader& r, const char* key) { return r.child(key).array_size(3) == 3; }

FitsRequest fits_request_from(const JsonReader& body) {
  body.only({"map", "pose", "robot"});
  FitsRequest r;
  r.map = map_id_from(body);
  r.pose = pose_from(body, "pose");
  r.has_heading = pose_has_heading(body, "pose");
  if (body.has("robot")) robot_from(body.child("robot"), r.robot);
  return r;
}

DemonstrationRequest demonstration_request_from(const JsonReader& body) {
  body.only({"map", "start", "goal", "kind", "robot"});
  DemonstrationRequest r;
  r.map = map_id_from(body);
  r.scenario.start = pose_from(body, "start");
  r.scenario.goal = body.point("goal");
  const std::string kind = body.string("kind", 16);
  if (kind == "ore") r.kind = Demonstration::Ore;
  else if (kind == "miner") r.kind = Demonstration::Miner;
  else if (kind == "vehicle") r.kind = Demonstration::Vehicle;
  else if (kind == "blocked") r.kind = Demonstration::Blocked;
  else invalid("kind: must be ore, miner, vehicle or blocked, got '" + kind.substr(0, 32) + "'");
  if (body.has("robot")) robot_from(body.child("robot"), r.robot);
  return r;
}

SimulateRequest simulate_request_from(const JsonReader& body, const EngineBudget& budget) {
  body.only({"map", "start", "goal", "obstacles", "options", "frames", "candidates", "record"});
  SimulateRequest r;
  r.map = map_id_from(body);
  r.scenario.start = pose_from(body, "start");
  r.scenario.goal = body.point("goal");
  r.params.max_obstacles = budget.max_obstacles;
  r.params.max_time = std::min(r.params.max_time, budget.max_sim_time_s);
  if (body.has("options")) simulation_options_from(body.child("options"), r.params);
  if (r.params.max_time > budget.max_sim_time_s) {
    invalid("options.max_time: at most " + std::to_string(budget.max_sim_time_s) + " s on this server");
  }
  r.params.max_obstacles = budget.max_obstacles;
  r.params.search.max_expansions = budget.max_expansions;
  r.params.search.max_time_ms = budget.max_time_ms;
  r.params.validate();
  if (body.has("obstacles")) obstacles_from(body.child("obstacles"), r.scenario, static_cast<std::size_t>(budget.max_obstacles));
  r.frames = body.boolean_or("frames", false);
  r.candidates = body.boolean_or("candidates", false);
  const std::string record = body.string_or("record", "none", 16);
  if (record != "none" && record != "mcap") invalid("record: must be none or mcap, got '" + record + "'");
  r.record_mcap = record == "mcap";
  return r;
}

namespace {

// What the plan result says besides the route: the options, the footprint and margin, and
// the start's manoeuvre when the start came with a heading.
json plan_extras(const Route& route, const SearchParams& params, const PlanningMapParams& map) {
  json j = {{"options", to_json(params)}, {"footprint", to_json(map.footprint)}, {"margin_m", map.margin},
            {"search_mode", route.hierarchical ? "hierarchical" : "flat"}};
  if (route.hierarchical) {
    json roadways = json::array();
    for (const RoadwayLeg& l : route.corridor.roadways) {
      roadways.push_back({{"edge", l.edge}, {"length_m", std::round(l.length_m * 100.0) / 100.0}});
    }
    // The edge ids are those of GET /api/v1/maps/{id}/graph.
    j["roadways"] = roadways;
    j["corridor"] = {{"cells", route.corridor.corridor_cells},
                     {"widenings", route.corridor.widenings},
                     {"full_search", route.corridor.full_search}};
  }
  if (route.has_start_heading && route.search.status == SearchStatus::Found) {
    j["start_manoeuvre"] = {{"kind", to_string(route.start_manoeuvre.manoeuvre)},
                            {"turn_rad", route.start_manoeuvre.turn_rad}};
  }
  return j;
}

}  // namespace

json plan_result_json(const Route& route, const SearchParams& params, const PlanningMapParams& map) {
  json j = to_json(route);
  j.update(plan_extras(route, params, map));
  return j;
}

std::string plan_result_text(const Route& route, const SearchParams& params, const PlanningMapParams& map) {
  return route_text(route, plan_extras(route, params, map));
}

}  // namespace drift::codec
