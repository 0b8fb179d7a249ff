#include "server/foxglove/simulation_recording.hpp"

namespace drift::foxglove {

SimulationRecording::SimulationRecording(const std::string& session_id, const PlanningMap& map, const RobotParams& robot,
                                         const Simulation& sim, bool candidates)
    : sim_(sim), sink_(out_, session_prefix(session_id), simulation_topics(candidates)), publisher_(sink_) {
  publisher_.map(map);
  publisher_.simulation_started(robot, sim);
}

void SimulationRecording::frame(const Frame& f) { publisher_.frame(f, sim_); }

std::string SimulationRecording::finish() {
  publisher_.simulation_ended(sim_.metrics());
  sink_.finish();
  return out_.str();
}

}  // namespace drift::foxglove
