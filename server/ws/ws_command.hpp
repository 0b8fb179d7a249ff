#pragma once
// The WebSocket commands a client sends (docs/ws_protocol.md), decoded strictly from one
// text message. Every problem is an EngineError naming the field; the session answers it
// with an error message and carries on.
#include <optional>
#include <string>
#include <string_view>

#include "engine/local/obstacles.hpp"
#include "server/codec/bounded_json.hpp"
#include "server/codec/request_json.hpp"

namespace drift::ws {

enum class CommandType { Plan, Simulate, Pause, Resume, Step, SetSpeed, AddObstacle, MoveObstacle, RemoveObstacle, Cancel };
const char* to_string(CommandType t);

struct WsCommand {
  CommandType type = CommandType::Cancel;
  std::string ref;                       // echoed on replies, so a client can match them
  codec::PlanRequest plan;               // Plan
  codec::SimulateRequest simulate;       // Simulate
  double speed = 1.0;                    // Simulate, SetSpeed: simulated seconds per second
  std::optional<StaticObstacle> static_obstacle;  // AddObstacle: one of these two
  std::optional<MovingObstacle> moving_obstacle;
  std::optional<AgentSpec> agent;
  int id = 0;                            // MoveObstacle, RemoveObstacle
  Point2 position;                       // MoveObstacle
};

inline constexpr double kMaxSpeed = 50.0;

WsCommand decode_ws_command(std::string_view text, const codec::JsonLimits& limits, const codec::EngineBudget& budget);

}  // namespace drift::ws
