#include "server/foxglove/run_publisher.hpp"

#include <cstdio>

#include "server/codec/json_text.hpp"

namespace drift::foxglove {

using nlohmann::json;

TimeNs RunPublisher::tick() { return now_ += 1'000'000; }

void RunPublisher::send(Topic topic, TimeNs t, const json& message) {
  sink_.publish(topic, t, codec::json_text(message));
}

template <class Encode>
void RunPublisher::send_if_wanted(Topic topic, TimeNs t, Encode encode) {
  if (sink_.wants(topic)) send(topic, t, encode());
}

void RunPublisher::log(LogLevel level, const std::string& text) { send(Topic::Log, now_, log_message(level, text, now_)); }

void RunPublisher::map(const PlanningMap& map) {
  grid_ = &map.grid();
  send(Topic::Map, now_, grid_message(map, codec::GridLayer::Cells, now_));
  send(Topic::MapWidth, now_, grid_message(map, codec::GridLayer::Width, now_));
}

void RunPublisher::on_batch(std::span<const Cell> opened, std::span<const Cell> closed) {
  if (!grid_) return;
  const TimeNs t = tick();
  const int batch = batch_++;
  send_if_wanted(Topic::Search, t, [&] { return search_message(opened, closed, *grid_, batch, t); });
}

void RunPublisher::on_raw(std::span<const Point2> raw) {
  const TimeNs t = tick();
  send(Topic::Smoothing, t, curve_message(raw, CurveKind::Raw, t));
}

void RunPublisher::on_candidate(std::span<const Point2> curve, int, double, bool within, bool free) {
  const TimeNs t = tick();
  send(Topic::Smoothing, t, curve_message(curve, within && free ? CurveKind::Candidate : CurveKind::Rejected, t));
}

void RunPublisher::on_result(std::span<const Point2> path, bool) {
  const TimeNs t = tick();
  send(Topic::Smoothing, t, curve_message(path, CurveKind::Result, t));
}

void RunPublisher::plan_result(const Route& route) {
  const TimeNs t = tick();
  send(Topic::RouteRaw, t, poses_message(route.path_m, t));
  send(Topic::RouteSmoothed, t, poses_message(route.smoothed.points.empty() ? std::span<const Point2>(route.path_m)
                                                                            : std::span<const Point2>(route.smoothed.points),
                                              t));
}

void RunPublisher::simulation_started(const RobotParams& robot, const Simulation& sim) {
  path_version_ = sim.path_version();
  send(Topic::RobotFootprint, now_, footprint_message(robot.footprint, now_));
  send(Topic::RouteSmoothed, now_, poses_message(sim.global_path(), now_));
}

void RunPublisher::frame(const Frame& f, const Simulation& sim) {
  const TimeNs t = now_ = time_ns(f.t);
  if (f.path_version != path_version_) {
    path_version_ = f.path_version;
    send(Topic::RouteSmoothed, t, poses_message(sim.global_path(), t));
  }
  send_if_wanted(Topic::Robot, t, [&] { return robot_transform(f.pose, t); });
  send_if_wanted(Topic::Agents, t, [&] { return agents_message(f, sim.static_obstacles(), t); });
  send_if_wanted(Topic::DwaCandidates, t, [&] { return trajectories_message(f.candidates, "dwa/candidates", t); });
  send_if_wanted(Topic::DwaChosen, t,
                 [&] { return trajectories_message(std::span<const Trajectory>(&f.chosen, 1), "dwa/chosen", t); });
  send_if_wanted(Topic::State, t, [&] { return state_message(f); });
}

void RunPublisher::simulation_ended(const RunMetrics& m) {
  char text[160];
  std::snprintf(text, sizeof text, "%s after %.1f s, %.1f m driven", to_string(m.status), m.time_s, m.distance_m);
  log(m.status == RunStatus::Reached ? LogLevel::Info : LogLevel::Warning, text);
}

}  // namespace drift::foxglove
