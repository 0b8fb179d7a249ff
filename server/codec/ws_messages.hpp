#pragma once
// The server's WebSocket messages (docs/ws_protocol.md), one encoder each, as JSON text.
// `ref` is the command's reference, echoed when not empty. Points are points_json's.
#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <vector>

#include "engine/global/astar.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/nav/frame.hpp"
#include "engine/nav/scenario.hpp"
#include "engine/robot/robot_params.hpp"
#include "engine/agents/agent.hpp"

namespace drift::codec {

struct HelloLimits {
  std::size_t max_message_bytes = 0;
  int max_obstacles = 0;
  double max_speed = 0.0;
};
// On connect: the protocol version, the session and its Foxglove topics, the limits.
std::string hello_message(const std::string& session, const std::string& foxglove_path,
                          const std::string& foxglove_topics, const HelloLimits& limits);
std::string error_message(const std::string& ref, const std::string& code, const std::string& message);
// A command taken; `extra` holds what it set (a speed), or null.
std::string ack_message(const std::string& command, const std::string& ref, const nlohmann::json& extra = nullptr);
std::string progress_message(const std::string& stage, double fraction);

// A plan's stream: its map, the smoothing's steps, its result, its end.
std::string plan_started_message(const std::string& map, const OccupancyGrid& grid);
std::string smoothing_raw_message(std::span<const Point2> raw);
std::string smoothing_candidate_message(std::span<const Point2> curve, int degree, double s, bool within, bool free);
std::string smoothing_result_message(std::span<const Point2> path, bool smoothed);
// result: the plan result as REST writes it (plan_result_text), embedded byte for byte.
std::string plan_result_message(const std::string& ref, const std::string& result);
std::string plan_done_message(const std::string& ref, const std::string& status, const SearchCounters* counters);

// A simulation's stream: its start, frames, replanned routes, obstacle edits, its end.
std::string simulation_message(const std::string& ref, const std::string& map, const RobotParams& robot,
                               std::span<const Point2> path, const std::vector<StaticObstacle>& statics,
                               const std::vector<MovingObstacle>& moving, const std::vector<AgentSpec>& agents);
std::string frame_message(const Frame& f, bool with_candidates);
std::string path_message(int version, std::span<const Point2> path);
std::string obstacles_message(const std::string& ref, const std::vector<StaticObstacle>& statics,
                              const std::vector<MovingObstacle>& moving, const std::vector<AgentSpec>& agents);
// status: the run's, or "cancelled" / "error"; metrics when the run has them.
std::string simulate_done_message(const std::string& ref, const std::string& status, const RunMetrics* metrics);

}  // namespace drift::codec
