#pragma once
// The bodies of the plan and simulate requests (REST and WebSocket share them), decoded
// strictly, and the plan result as `drift plan` prints it.
//
// Plan:     {"map": id, "start": [x, y] or [x, y, theta], "goal": [x, y],
//            "options": {"heuristic": "octile", "corner_rule": true,
//            "width_term": "off"|"h"|"g", "lambda": 2, "smoothing": "auto"|"off"|{"k": 3, "s": 0.5},
//            "max_deviation": m, "max_expansions": n, "max_time_ms": t},
//            "robot": {...} (robot_json.hpp; the footprint and margin plan)}
// Simulate: {"map": id, "start": [x, y] or [x, y, theta], "goal": [x, y],
//            "obstacles": {...} (sim_json.hpp), "options": {"robot", "dwa", "mode",
//            "predict", "max_time"}, "frames": false, "candidates": false}
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "engine/nav/route_planner.hpp"
#include "engine/nav/fusion_params.hpp"
#include "engine/nav/scenario.hpp"
#include "engine/nav/scenario_generator.hpp"
#include "server/codec/json_reader.hpp"

namespace drift::codec {

// What a server allows one request to spend; a request may ask for less, never more.
struct EngineBudget {
  long long max_expansions = 50'000'000;
  double max_time_ms = 20'000.0;
  double max_sim_time_s = 600.0;
  int max_obstacles = 64;
};

// options.search: "hierarchical" (the corridor of the roadway graph, corridor_search.hpp),
// "flat" (the full improved A*), or "auto": hierarchical on maps of kHierarchicalFromCells
// cells or more.
enum class SearchMode { Auto, Hierarchical, Flat };
inline constexpr std::int64_t kHierarchicalFromCells = 4'000'000;
bool hierarchical(SearchMode mode, std::int64_t map_cells);

struct PlanRequest {
  std::string map;
  SearchMode search = SearchMode::Auto;
  Pose2 start;
  bool start_has_heading = false;  // [x, y, theta] given
  Point2 goal;
  RouteOptions options;
  RobotParams robot;
};

struct SimulateRequest {
  std::string map;
  Scenario scenario;
  SimulationParams params;
  bool frames = false;
  bool candidates = false;
  bool record_mcap = false;  // "record": "mcap": keep the run as an MCAP file (REST only)
};

// Fits:     {"map": id, "pose": [x, y] or [x, y, theta], "robot": {...}}: may the footprint
//            stand there (at that heading, or at which of 16 headings), by the clearance rule.
struct FitsRequest {
  std::string map;
  Pose2 pose;
  bool has_heading = false;
  RobotParams robot;
};

// Demonstration: {"map": id, "start": [x, y, theta], "goal": [x, y], "kind": "ore" | "miner" |
//            "vehicle" | "blocked", "robot": {...}}: the trainers' scenes placed on the route.
struct DemonstrationRequest {
  std::string map;
  Scenario scenario;  // start and goal
  Demonstration kind = Demonstration::Miner;
  RobotParams robot;
};

// A map id as a request gives it: a string, checked later by the map store.
std::string map_id_from(const JsonReader& r);
RouteOptions route_options_from(const JsonReader& options, const EngineBudget& budget);
PlanRequest plan_request_from(const JsonReader& body, const EngineBudget& budget);
SimulateRequest simulate_request_from(const JsonReader& body, const EngineBudget& budget);
FitsRequest fits_request_from(const JsonReader& body);
DemonstrationRequest demonstration_request_from(const JsonReader& body);
Pose2 pose_from(const JsonReader& r, const char* key);  // [x, y] or [x, y, theta]
bool pose_has_heading(const JsonReader& r, const char* key);

// The route with the options and the footprint and margin it was planned with: what
// `drift plan` prints and what the plan route answers.
nlohmann::json plan_result_json(const Route& route, const SearchParams& params, const PlanningMapParams& map);
// The same as text, fast (route_text): what the CLI prints and the REST route answers.
std::string plan_result_text(const Route& route, const SearchParams& params, const PlanningMapParams& map);

}  // namespace drift::codec
