#pragma once
// JSON for simulations: obstacles and options in, frames and run metrics out. Shared by
// `drift simulate` and the server.
//
// Obstacles: {"static": [{"id": 1, "circle": [x, y], "radius": r} |
//                        {"id": 2, "polygon": [[x, y], ...]}],
//             "moving": [{"id": 3, "position": [x, y], "radius": r, "velocity": [vx, vy]} |
//                        {"id": 4, "position": [x, y], "radius": r, "waypoints": [[x, y], ...],
//                         "speed": s, "loop": false, "start_time": t}]}
//             "agents": [{"id": 5, "kind": "miner" | "vehicle", "route": [[x, y], ...],
//                         "speed": 1.2, "behaviour": "non_reactive" | "yielding",
//                         "side": "right" | "left" | "centre", "start_time": 0,
//                         "radius": 0.35 (miners), "length": 4, "width": 2 (vehicles)}]}
// Ids are optional (numbered from 1 in order when missing).
#include <nlohmann/json_fwd.hpp>

#include "engine/agents/agent.hpp"
#include "engine/nav/frame.hpp"
#include "engine/nav/fusion_params.hpp"
#include "engine/nav/scenario.hpp"
#include "server/codec/json_reader.hpp"

namespace drift::codec {

StaticObstacle static_obstacle_from(const JsonReader& r, int default_id);
MovingObstacle moving_obstacle_from(const JsonReader& r, int default_id);
AgentSpec agent_from(const JsonReader& r, int default_id);
// Fills scenario.statics and scenario.moving from an obstacles object.
void obstacles_from(const JsonReader& r, Scenario& scenario, std::size_t max_obstacles);
// Applies {"robot": {...}, "dwa": {...}, "mode": "classic"|"improved", "predict": bool,
// "prediction": "sensing"|"oracle", "safety": {...}, "max_time": s}.
void simulation_options_from(const JsonReader& r, SimulationParams& params);

nlohmann::json to_json(const Frame& f, bool with_candidates = true);
nlohmann::json to_json(const RunMetrics& m);
nlohmann::json obstacles_json(const std::vector<StaticObstacle>& statics, const std::vector<MovingObstacle>& moving,
                              const std::vector<AgentSpec>& agents);

}  // namespace drift::codec
