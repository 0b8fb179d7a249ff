#include "server/ws/ws_command.hpp"

#include <nlohmann/json.hpp>

#include "engine/core/engine_error.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/sim_json.hpp"

namespace drift::ws {

using nlohmann::json;

const char* to_string(CommandType t) {
  switch (t) {
    case CommandType::Plan: return "plan";
    case CommandType::Simulate: return "simulate";
    case CommandType::Pause: return "pause";
    case CommandType::Resume: return "resume";
    case CommandType::Step: return "step";
    case CommandType::SetSpeed: return "set_speed";
    case CommandType::AddObstacle: return "add_obstacle";
    case CommandType::MoveObstacle: return "move_obstacle";
    case CommandType::RemoveObstacle: return "remove_obstacle";
    case CommandType::Cancel: return "cancel";
  }
  return "cancel";
}

WsCommand decode_ws_command(std::string_view text, const codec::JsonLimits& limits, const codec::EngineBudget& budget) {
  json j = codec::parse_bounded_json(text, limits);
  const codec::JsonReader r(j, "");
  if (!j.is_object()) throw EngineError(ErrorCode::InvalidArgument, "a command must be a JSON object");
  WsCommand c;
  const std::string type = r.string("type", 32);
  c.ref = r.string_or("ref", "", 64);
  json rest = j;
  rest.erase("type");
  rest.erase("ref");
  const codec::JsonReader body(rest, "");
  static const CommandType all[] = {CommandType::Plan,        CommandType::Simulate,     CommandType::Pause,
                                    CommandType::Resume,      CommandType::Step,         CommandType::SetSpeed,
                                    CommandType::AddObstacle, CommandType::MoveObstacle, CommandType::RemoveObstacle,
                                    CommandType::Cancel};
  bool known = false;
  for (CommandType t : all) {
    if (type == to_string(t)) {
      c.type = t;
      known = true;
    }
  }
  if (!known) {
    throw EngineError(ErrorCode::InvalidArgument,
                      "type: unknown command '" + type +
                          "' (plan, simulate, pause, resume, step, set_speed, add_obstacle, move_obstacle, "
                          "remove_obstacle, cancel)");
  }
  switch (c.type) {
    case CommandType::Plan:
      c.plan = codec::plan_request_from(body, budget);
      break;
    case CommandType::Simulate: {
      c.speed = body.number_or("speed", 1.0, 0.01, kMaxSpeed);
      rest.erase("speed");
      c.simulate = codec::simulate_request_from(codec::JsonReader(rest, ""), budget);
      if (c.simulate.record_mcap) {
        throw EngineError(ErrorCode::InvalidArgument, "record: live sessions are not recorded; watch them on /api/v1/foxglove, or POST /api/v1/simulate with it");
      }
      break;
    }
    case CommandType::SetSpeed:
      body.only({"speed"});
      c.speed = body.number("speed", 0.01, kMaxSpeed);
      break;
    case CommandType::AddObstacle:
      body.only({"static", "moving", "agent"});
      if (static_cast<int>(body.has("static")) + body.has("moving") + body.has("agent") != 1) {
        throw EngineError(ErrorCode::InvalidArgument, "add_obstacle takes one of 'static', 'moving' or 'agent'");
      }
      if (body.has("static")) {
        c.static_obstacle = codec::static_obstacle_from(body.child("static"), 0);
      } else if (body.has("moving")) {
        c.moving_obstacle = codec::moving_obstacle_from(body.child("moving"), 0);
      } else {
        c.agent = codec::agent_from(body.child("agent"), 0);
        validate(*c.agent, 0);
      }
      break;
    case CommandType::MoveObstacle:
      body.only({"id", "position"});
      c.id = static_cast<int>(body.integer("id", 1, 1'000'000'000));
      c.position = body.point("position");
      break;
    case CommandType::RemoveObstacle:
      body.only({"id"});
      c.id = static_cast<int>(body.integer("id", 1, 1'000'000'000));
      break;
    case CommandType::Pause:
    case CommandType::Resume:
    case CommandType::Step:
    case CommandType::Cancel:
      body.only({});
      break;
  }
  return c;
}

}  // namespace drift::ws
