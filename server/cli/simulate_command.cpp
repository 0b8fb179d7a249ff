// `drift simulate`: one run of the fused planner on a map file, to the end, unthrottled.
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/grid/map_file.hpp"
#include "engine/nav/simulation.hpp"
#include "server/cli/cli_args.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/robot_args.hpp"
#include "server/cli/run_command.hpp"
#include "server/codec/robot_json.hpp"
#include "server/codec/sim_json.hpp"
#include "server/foxglove/simulation_recording.hpp"

namespace drift::cli {

namespace {

using nlohmann::json;

constexpr const char* kSimulateUsage =
    "usage: drift simulate --map FILE --start X,Y[,THETA] --goal X,Y [--obstacles FILE.json]\n"
    "                      [--dwa classic|improved] [--predict on|off] [--frames OUT.jsonl] [--mcap OUT.mcap]\n"
    "                      [--candidates] [--max-time S] [--prediction sensing|oracle]\n"
    "                      [--footprint rect:LxW|circle:R|poly:x1,y1;x2,y2;...] [--radius R] [--margin M]\n";
constexpr std::uint64_t kMaxObstacleFileBytes = 4 * 1024 * 1024;

}  // namespace

int run_simulate(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_command("simulate", kSimulateUsage, err, [&]() -> int {
    const CliArgs a(args, {"map", "start", "goal", "obstacles", "dwa", "predict", "frames", "mcap", "max-time", "radius", "footprint",
                     "margin", "prediction"},
                    {"candidates", "help"});
    if (a.has("help")) {
      out << kSimulateUsage;
      return 0;
    }
    if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional().front() + "'");
    const auto map_path = a.get("map");
    if (!map_path) throw UsageError("--map FILE is required");
    const auto start_text = a.get("start");
    if (!start_text) throw UsageError("--start X,Y[,THETA] is required");
    Scenario scenario;
    scenario.start = a.pose("start");
    scenario.goal = a.pair("goal");
    SimulationParams params;
    const std::string mode = a.get_or("dwa", "improved");
    if (mode == "classic") {
      params.dwa = DwaParams::classic();
    } else if (mode != "improved") {
      throw UsageError("--dwa must be classic or improved");
    }
    if (const auto p = a.get("predict")) {
      if (*p != "on" && *p != "off") throw UsageError("--predict must be on or off");
      params.dwa.predict_moving = *p == "on";
    }
    params.max_time = a.number("max-time", params.max_time);
    if (const auto p = a.get("prediction")) {
      if (*p != "sensing" && *p != "oracle") throw UsageError("--prediction must be sensing or oracle");
      params.prediction = *p == "oracle" ? PredictionSource::Oracle : PredictionSource::Sensing;
    }
    apply_robot_args(a, params.robot);
    params.validate();
    if (const auto file = a.get("obstacles")) {
      json doc;
      try {
        doc = json::parse(read_file(*file, kMaxObstacleFileBytes));
      } catch (const json::exception& e) {
        throw EngineError(ErrorCode::InvalidFormat, "'" + *file + "' is not valid JSON: " + e.what());
      }
      codec::obstacles_from(codec::JsonReader(doc, "obstacles"), scenario, static_cast<std::size_t>(params.max_obstacles));
    }
    const PlanningMap map(read_map_file(*map_path), PlanningMapParams::for_robot(params.robot));
    Simulation sim(map, scenario, params);

    const auto frames_path = a.get("frames");
    std::string frames;
    const bool candidates = a.has("candidates");
    // --mcap: the topics and schemas of the live Foxglove stream (docs/foxglove.md).
    const auto mcap_path = a.get("mcap");
    std::optional<foxglove::SimulationRecording> recording;
    if (mcap_path) recording.emplace("cli", map, params.robot, sim, candidates);
    Frame last;
    do {
      last = sim.step();
      if (frames_path) frames += codec::to_json(last, candidates).dump() + "\n";
      if (recording) recording->frame(last);
    } while (!sim.done());
    if (frames_path) write_file_atomically(*frames_path, frames);
    if (recording) write_file_atomically(*mcap_path, recording->finish());
    json j = codec::to_json(sim.metrics());
    j["path_length_m"] = 0.0;
    const auto& path = sim.global_path();
    for (std::size_t i = 1; i < path.size(); ++i) {
      j["path_length_m"] = j["path_length_m"].get<double>() + std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    }
    j["dwa"] = mode;
    j["predict"] = params.dwa.predict_moving;
    j["prediction"] = params.prediction == PredictionSource::Oracle ? "oracle" : "sensing";
    j["footprint"] = codec::to_json(params.robot.footprint);
    out << j.dump() << "\n";
    return sim.metrics().status == RunStatus::Reached ? 0 : 3;
  });
}

}  // namespace drift::cli
