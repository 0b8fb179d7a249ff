#include "server/codec/ws_messages.hpp"

#include "server/codec/engine_json.hpp"
#include "server/codec/json_text.hpp"
#include "server/codec/points_json.hpp"
#include "server/codec/robot_json.hpp"
#include "server/codec/sim_json.hpp"

namespace drift::codec {

using nlohmann::json;

namespace {

std::string with_ref(json m, const std::string& ref) {
  if (!ref.empty()) m["ref"] = ref;
  return json_text(m);
}

}  // namespace

std::string hello_message(const std::string& session, const std::string& foxglove_path,
                          const std::string& foxglove_topics, const HelloLimits& limits) {
  return json_text({{"type", "hello"},
                    {"protocol", 1},
                    {"session", session},
                    {"foxglove", {{"path", foxglove_path}, {"topics", foxglove_topics}}},
                    {"limits",
                     {{"max_message_bytes", limits.max_message_bytes},
                      {"max_obstacles", limits.max_obstacles},
                      {"max_speed", limits.max_speed}}}});
}

std::string error_message(const std::string& ref, const std::string& code, const std::string& message) {
  return with_ref({{"type", "error"}, {"error", {{"code", code}, {"message", message}}}}, ref);
}

std::string ack_message(const std::string& command, const std::string& ref, const json& extra) {
  json m = extra.is_object() ? extra : json::object();
  m["type"] = "ack";
  m["command"] = command;
  return with_ref(std::move(m), ref);
}

std::string progress_message(const std::string& stage, double fraction) {
  return json_text({{"type", "progress"}, {"stage", stage}, {"fraction", fraction}});
}

std::string plan_started_message(const std::string& map, const OccupancyGrid& g) {
  return json_text({{"type", "plan_started"}, {"map", map}, {"width", g.width()}, {"height", g.height()},
                    {"resolution", g.resolution()}, {"origin", {g.origin().x, g.origin().y}}});
}

std::string smoothing_raw_message(std::span<const Point2> raw) {
  return json_text({{"type", "smoothing"}, {"phase", "raw"}, {"points", points_json(raw)}});
}

std::string smoothing_candidate_message(std::span<const Point2> curve, int degree, double s, bool within, bool free) {
  return json_text({{"type", "smoothing"}, {"phase", "candidate"}, {"degree", degree}, {"s", s},
                    {"within_deviation", within}, {"collision_free", free}, {"points", points_json(curve)}});
}

std::string smoothing_result_message(std::span<const Point2> path, bool smoothed) {
  return json_text({{"type", "smoothing"}, {"phase", "result"}, {"smoothed", smoothed}, {"points", points_json(path)}});
}

std::string plan_result_message(const std::string& ref, const std::string& result) {
  std::string out = with_ref({{"type", "plan_result"}}, ref);
  out.pop_back();  // the closing brace: the result follows
  out.append(",\"result\":").append(result).append("}");
  return out;
}

std::string plan_done_message(const std::string& ref, const std::string& status, const SearchCounters* counters) {
  json m = {{"type", "done"}, {"job", "plan"}, {"status", status}};
  if (counters) m["counters"] = to_json(*counters);
  return with_ref(std::move(m), ref);
}

std::string simulation_message(const std::string& ref, const std::string& map, const RobotParams& robot,
                               std::span<const Point2> path, const std::vector<StaticObstacle>& statics,
                               const std::vector<MovingObstacle>& moving, const std::vector<AgentSpec>& agents) {
  return with_ref({{"type", "simulation"},
                   {"map", map},
                   {"dt", robot.dt},
                   {"robot", to_json(robot)},
                   {"path", points_json(path)},
                   {"obstacles", obstacles_json(statics, moving, agents)}},
                  ref);
}

std::string frame_message(const Frame& f, bool with_candidates) {
  json m = to_json(f, with_candidates);
  m["type"] = "frame";
  return json_text(m);
}

std::string path_message(int version, std::span<const Point2> path) {
  return json_text({{"type", "path"}, {"version", version}, {"path", points_json(path)}});
}

std::string obstacles_message(const std::string& ref, const std::vector<StaticObstacle>& statics,
                              const std::vector<MovingObstacle>& moving, const std::vector<AgentSpec>& agents) {
  return with_ref({{"type", "obstacles"}, {"obstacles", obstacles_json(statics, moving, agents)}}, ref);
}

std::string simulate_done_message(const std::string& ref, const std::string& status, const RunMetrics* metrics) {
  json m = {{"type", "done"}, {"job", "simulate"}, {"status", status}};
  if (metrics) m["metrics"] = to_json(*metrics);
  return with_ref(std::move(m), ref);
}

}  // namespace drift::codec
