#include "server/codec/sim_json.hpp"

#include <nlohmann/json.hpp>

#include "engine/core/engine_error.hpp"
#include "server/codec/points_json.hpp"
#include "server/codec/robot_json.hpp"

namespace drift::codec {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxVertices = 64;

json contacts_json(const std::vector<Contact>& contacts) {
  json out = json::array();
  for (const Contact& c : contacts) {
    out.push_back({{"t", c.t}, {"id", c.id}, {"robot_v", c.robot_v}, {"robot_w", c.robot_w},
                   {"mover_speed", c.mover_speed}, {"at_fault", c.at_fault}});
  }
  return out;
}

json trajectory_json(const Trajectory& t) {
  json pts = json::array();
  for (const Point2& p : t.points) pts.push_back(point_json(p));
  return {{"v", t.v}, {"w", t.w}, {"cost", t.cost}, {"admissible", t.admissible}, {"points", std::move(pts)}};
}

}  // namespace

StaticObstacle static_obstacle_from(const JsonReader& r, int default_id) {
  r.only({"id", "circle", "radius", "polygon"});
  StaticObstacle o;
  o.id = static_cast<int>(r.integer_or("id", default_id, 1, 1'000'000'000));
  if (r.has("polygon")) {
    if (r.has("circle") || r.has("radius")) throw EngineError(ErrorCode::InvalidArgument, r.path() + ": a polygon or a circle, not both");
    o.is_polygon = true;
    o.polygon = r.points("polygon", kMaxVertices);
  } else {
    o.centre = r.point("circle");
    o.radius = r.number("radius", 1e-6, 100.0);
  }
  validate(o);
  return o;
}

MovingObstacle moving_obstacle_from(const JsonReader& r, int default_id) {
  r.only({"id", "position", "radius", "velocity", "waypoints", "speed", "loop", "start_time"});
  MovingObstacle o;
  o.id = static_cast<int>(r.integer_or("id", default_id, 1, 1'000'000'000));
  o.start = r.point("position");
  o.radius = r.number_or("radius", 0.3, 1e-6, 20.0);
  if (r.has("waypoints")) {
    if (r.has("velocity")) throw EngineError(ErrorCode::InvalidArgument, r.path() + ": waypoints or a velocity, not both");
    o.waypoints = r.points("waypoints", kMaxVertices);
    o.speed = r.number("speed", 0.0, 50.0);
    o.loop = r.boolean_or("loop", false);
  } else if (r.has("velocity")) {
    o.velocity = r.point("velocity");
  }
  o.start_time = r.number_or("start_time", 0.0, 0.0, 1e6);
  validate(o);
  return o;
}

AgentSpec agent_from(const JsonReader& r, int default_id) {
  r.only({"id", "kind", "route", "speed", "behaviour", "side", "start_time", "radius", "length", "width"});
  AgentSpec a;
  a.id = static_cast<int>(r.integer_or("id", default_id, 1, 1'000'000'000));
  const std::string kind = r.string("kind", 16);
  if (kind == "miner") a.kind = AgentKind::Miner;
  else if (kind == "vehicle") a.kind = AgentKind::Vehicle;
  else throw EngineError(ErrorCode::InvalidArgument, r.path() + ".kind: must be miner or vehicle, got '" + kind.substr(0, 32) + "'");
  a.route = r.points("route", 64);
  a.speed = r.number("speed", 1e-9, 1e6);
  const std::string behaviour = r.string_or("behaviour", "non_reactive", 16);
  if (behaviour == "non_reactive") a.behaviour = AgentBehaviour::NonReactive;
  else if (behaviour == "yielding") a.behaviour = AgentBehaviour::Yielding;
  else throw EngineError(ErrorCode::InvalidArgument, r.path() + ".behaviour: must be non_reactive or yielding, got '" + behaviour.substr(0, 32) + "'");
  const std::string side = r.string_or("side", "right", 16);
  if (side == "right") a.side = AgentSide::Right;
  else if (side == "left") a.side = AgentSide::Left;
  else if (side == "centre") a.side = AgentSide::Centre;
  else throw EngineError(ErrorCode::InvalidArgument, r.path() + ".side: must be right, left or centre, got '" + side.substr(0, 32) + "'");
  a.start_time = r.number_or("start_time", 0.0, 0.0, 1e6);
  a.radius = r.number_or("radius", a.radius, 0.1, 1.0);
  a.length = r.number_or("length", a.length, 0.5, 20.0);
  a.width = r.number_or("width", a.width, 0.5, 6.0);
  return a;
}

void obstacles_from(const JsonReader& r, Scenario& scenario, std::size_t max_obstacles) {
  r.only({"static", "moving", "agents"});
  int next_id = 1;
  if (r.has("static")) {
    const JsonReader list = r.child("static");
    const std::size_t n = list.array_size(max_obstacles);
    for (std::size_t i = 0; i < n; ++i) scenario.statics.push_back(static_obstacle_from(list.item(i), next_id++));
  }
  if (r.has("moving")) {
    const JsonReader list = r.child("moving");
    const std::size_t n = list.array_size(max_obstacles);
    for (std::size_t i = 0; i < n; ++i) scenario.moving.push_back(moving_obstacle_from(list.item(i), next_id++));
  }
  if (r.has("agents")) {
    const JsonReader list = r.child("agents");
    const std::size_t n = list.array_size(max_obstacles);
    for (std::size_t i = 0; i < n; ++i) {
      AgentSpec a = agent_from(list.item(i), next_id++);
      validate(a, static_cast<int>(i));
      scenario.agents.push_back(std::move(a));
    }
  }
  if (scenario.statics.size() + scenario.moving.size() + scenario.agents.size() > max_obstacles) {
    throw EngineError(ErrorCode::TooLarge, "more than " + std::to_string(max_obstacles) + " obstacles and agents");
  }
}

void simulation_options_from(const JsonReader& r, SimulationParams& p) {
  r.only({"robot", "dwa", "mode", "predict", "prediction", "safety", "max_time"});
  const std::string mode = r.string_or("mode", "improved", 16);
  if (mode == "classic") {
    p.dwa = DwaParams::classic();
  } else if (mode != "improved") {
    throw EngineError(ErrorCode::InvalidArgument, "mode must be 'classic' or 'improved', got '" + mode.substr(0, 32) + "'");
  }
  if (r.has("predict")) p.dwa.predict_moving = r.boolean_or("predict", true);
  const std::string prediction = r.string_or("prediction", "sensing", 16);
  if (prediction == "oracle") p.prediction = PredictionSource::Oracle;
  else if (prediction != "sensing")
    throw EngineError(ErrorCode::InvalidArgument, "options.prediction: must be sensing or oracle, got '" + prediction.substr(0, 32) + "'");
  if (r.has("safety")) {
    const JsonReader safety = r.child("safety");
    safety.only({"enabled", "stop_margin", "spread", "reach", "resume_after", "slow_ttc", "approach_distance",
                 "approach_speed"});
    SafetyParams& sp = p.safety;
    sp.enabled = safety.boolean_or("enabled", sp.enabled);
    sp.stop_margin = safety.number_or("stop_margin", sp.stop_margin, 0.0, 30.0);
    sp.spread = safety.number_or("spread", sp.spread, 0.0, 5.0);
    sp.reach = safety.number_or("reach", sp.reach, 0.0, 5.0);
    sp.resume_after = safety.number_or("resume_after", sp.resume_after, 0.0, 10.0);
    sp.slow_ttc = safety.number_or("slow_ttc", sp.slow_ttc, 0.0, 30.0);
    sp.approach_distance = safety.number_or("approach_distance", sp.approach_distance, 0.0, 20.0);
    sp.approach_speed = safety.number_or("approach_speed", sp.approach_speed, 0.01, 20.0);
  }
  p.max_time = r.number_or("max_time", p.max_time, 1.0, 86400.0);
  if (r.has("robot")) robot_from(r.child("robot"), p.robot);
  if (r.has("dwa")) {
    const JsonReader dwa = r.child("dwa");
    dwa.only({"v_resolution", "w_resolution", "horizon", "target_window", "goal_weight", "velocity_weight",
              "obstacle_weight", "deviation_weight", "max_deviation", "sensing_range"});
    DwaParams& d = p.dwa;
    d.v_resolution = dwa.number_or("v_resolution", d.v_resolution, 1e-4, 10.0);
    d.w_resolution = dwa.number_or("w_resolution", d.w_resolution, 1e-4, 10.0);
    d.horizon = dwa.number_or("horizon", d.horizon, 0.01, 30.0);
    d.target_window = dwa.number_or("target_window", d.target_window, 0.01, 30.0);
    d.goal_weight = dwa.number_or("goal_weight", d.goal_weight, 0.0, 1000.0);
    d.velocity_weight = dwa.number_or("velocity_weight", d.velocity_weight, 0.0, 1000.0);
    d.obstacle_weight = dwa.number_or("obstacle_weight", d.obstacle_weight, 0.0, 1000.0);
    d.deviation_weight = dwa.number_or("deviation_weight", d.deviation_weight, 0.0, 1000.0);
    d.max_deviation = dwa.number_or("max_deviation", d.max_deviation, 0.01, 100.0);
    d.sensing_range = dwa.number_or("sensing_range", d.sensing_range, 0.1, 1000.0);
  }
  p.validate();
}

json to_json(const Frame& f, bool with_candidates) {
  json moving = json::array();
  for (const ObstacleState& o : f.moving) {
    moving.push_back({{"id", o.id}, {"position", point_json(o.position)}, {"radius", o.radius}, {"sensed", o.sensed}});
  }
  json agents = json::array();
  for (const AgentState& a : f.agents) {
    agents.push_back({{"id", a.id}, {"kind", to_string(a.kind)}, {"x", a.pose.x}, {"y", a.pose.y}, {"theta", a.pose.theta},
                      {"speed", a.speed}});
  }
  json j = {{"step", f.step},
            {"t", f.t},
            {"pose", {{"x", f.pose.x}, {"y", f.pose.y}, {"theta", f.pose.theta}}},
            {"v", f.v},
            {"w", f.w},
            {"status", to_string(f.status)},
            {"sub_goal", point_json(f.sub_goal)},
            {"sub_goal_index", f.sub_goal_index},
            {"admissible", f.admissible},
            {"path_blocked", f.path_blocked},
            {"path_version", f.path_version},
            {"min_gap", f.min_gap},
            {"moving", std::move(moving)},
            {"agents", std::move(agents)},
            {"safety", {{"action", to_string(f.safety)}, {"ttc", f.ttc}}},
            {"chosen", trajectory_json(f.chosen)}};
  if (with_candidates) {
    json c = json::array();
    for (const Trajectory& t : f.candidates) c.push_back(trajectory_json(t));
    j["candidates"] = std::move(c);
  }
  return j;
}

json to_json(const RunMetrics& m) {
  return {{"status", to_string(m.status)},
          {"collided_with", m.collided_with},
          {"time_s", m.time_s},
          {"time_to_goal_s", m.time_to_goal_s},
          {"distance_m", m.distance_m},
          {"min_obstacle_distance_m", m.min_obstacle_distance_m},
          {"mean_deviation_m", m.mean_deviation_m},
          {"max_deviation_m", m.max_deviation_m},
          {"w_std", m.w_std},
          {"w_variation", m.w_variation},
          {"mean_speed", m.mean_speed},
          {"replans", m.replans},
          {"steps", m.steps},
          {"collisions", {{"at_fault", m.collisions_at_fault}, {"not_at_fault", m.collisions_not_at_fault}}},
          {"contacts", contacts_json(m.contacts)},
          {"waited_s", m.waited_s}};
}

json obstacles_json(const std::vector<StaticObstacle>& statics, const std::vector<MovingObstacle>& moving,
                    const std::vector<AgentSpec>& agents) {
  json s = json::array(), m = json::array(), a = json::array();
  for (const AgentSpec& spec : agents) {
    json j = {{"id", spec.id},           {"kind", to_string(spec.kind)},       {"speed", spec.speed},
              {"behaviour", to_string(spec.behaviour)}, {"side", to_string(spec.side)}, {"start_time", spec.start_time}};
    json route = json::array();
    for (const Point2& p : spec.route) route.push_back(point_json(p));
    j["route"] = std::move(route);
    if (spec.kind == AgentKind::Miner) {
      j["radius"] = spec.radius;
    } else {
      j["length"] = spec.length;
      j["width"] = spec.width;
    }
    a.push_back(std::move(j));
  }
  for (const StaticObstacle& o : statics) {
    if (o.is_polygon) {
      json poly = json::array();
      for (const Point2& p : o.polygon) poly.push_back(point_json(p));
      s.push_back({{"id", o.id}, {"polygon", std::move(poly)}});
    } else {
      s.push_back({{"id", o.id}, {"circle", point_json(o.centre)}, {"radius", o.radius}});
    }
  }
  for (const MovingObstacle& o : moving) {
    json j = {{"id", o.id}, {"position", point_json(o.start)}, {"radius", o.radius}, {"start_time", o.start_time}};
    if (o.waypoints.empty()) {
      j["velocity"] = point_json(o.velocity);
    } else {
      json wps = json::array();
      for (const Point2& p : o.waypoints) wps.push_back(point_json(p));
      j["waypoints"] = std::move(wps);
      j["speed"] = o.speed;
      j["loop"] = o.loop;
    }
    m.push_back(std::move(j));
  }
  return {{"static", std::move(s)}, {"moving", std::move(m)}, {"agents", std::move(a)}};
}

}  // namespace drift::codec
