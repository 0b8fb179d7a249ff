#include "server/ws/sim_run.hpp"

#include <algorithm>

#include "server/codec/ws_messages.hpp"

namespace drift::ws {

SimRun::SimRun(http::ServerContext& ctx, const std::string& session_id, const codec::SimulateRequest& request,
               const std::string& ref)
    : ctx_(ctx),
      request_(request),
      ref_(ref),
      channels_(std::make_unique<foxglove::HubSink>(ctx.foxglove, session_id, foxglove::simulation_topics())),
      foxglove_(std::make_unique<foxglove::RunPublisher>(*channels_)) {}

bool SimRun::set_up(SessionOutput& out) {
  out.send(codec::progress_message("planning", 0.0));
  auto map = ctx_.store.planning_map(request_.map, PlanningMapParams::for_robot(request_.params.robot));
  std::lock_guard lock(m_);
  map_ = map;
  sim_ = std::make_unique<Simulation>(*map_, request_.scenario, request_.params);
  path_version_ = sim_->path_version();
  if (cancelled_) return false;  // the client cancelled while it was set up
  foxglove_->map(*map_);
  foxglove_->simulation_started(request_.params.robot, *sim_);
  out.send(codec::simulation_message(ref_, request_.map, request_.params.robot, sim_->global_path(),
                                     sim_->static_obstacles(), sim_->moving_obstacles(), sim_->agents().specs()));
  return true;
}

std::optional<std::string> SimRun::step(SessionOutput& out) {
  std::lock_guard lock(m_);
  if (!sim_) return std::nullopt;
  const Frame f = sim_->step();
  if (sim_->path_version() != path_version_) {
    path_version_ = sim_->path_version();
    out.send(codec::path_message(path_version_, sim_->global_path()));
  }
  out.send_frame(codec::frame_message(f, request_.candidates));
  if (foxglove_) foxglove_->frame(f, *sim_);
  if (!sim_->done()) return std::nullopt;
  const RunMetrics metrics = sim_->metrics();
  if (foxglove_) foxglove_->simulation_ended(metrics);
  foxglove_.reset();
  channels_.reset();  // the run's channels end with it
  return codec::simulate_done_message(ref_, to_string(metrics.status), &metrics);
}

void SimRun::edit(const WsCommand& c, SessionOutput& out) {
  std::lock_guard lock(m_);
  if (!sim_) return;
  try {
    Simulation& sim = *sim_;
    auto next_id = [&] {
      int id = 0;
      for (const auto& o : sim.static_obstacles()) id = std::max(id, o.id);
      for (const auto& o : sim.moving_obstacles()) id = std::max(id, o.id);
      for (std::size_t i = 0; i < sim.agents().size(); ++i) id = std::max(id, sim.agents().spec(i).id);
      return id + 1;
    };
    if (c.static_obstacle) {
      StaticObstacle o = *c.static_obstacle;
      if (o.id == 0) o.id = next_id();
      sim.add_static_obstacle(o);
    } else if (c.moving_obstacle) {
      MovingObstacle o = *c.moving_obstacle;
      if (o.id == 0) o.id = next_id();
      sim.add_moving_obstacle(o);
    } else if (c.agent) {
      AgentSpec a = *c.agent;
      if (a.id == 0) a.id = next_id();
      sim.add_agent(a);
    } else if (c.type == CommandType::MoveObstacle) {
      sim.move_obstacle(c.id, c.position);
    } else {
      sim.remove_obstacle(c.id);
    }
    out.send(codec::obstacles_message(c.ref, sim.static_obstacles(), sim.moving_obstacles(), sim.agents().specs()));
  } catch (...) {
    out.send(current_error_message(c.ref));
  }
}

std::string SimRun::cancelled_message() {
  std::lock_guard lock(m_);
  if (!sim_) return codec::simulate_done_message("", "cancelled", nullptr);
  const RunMetrics metrics = sim_->metrics();
  return codec::simulate_done_message("", "cancelled", &metrics);
}

}  // namespace drift::ws
