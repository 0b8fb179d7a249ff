#pragma once
// SimulationRecording: one whole simulation as an MCAP file, as `drift simulate --mcap`
// and POST /api/v1/simulate {"record": "mcap"} make it: the map, the robot and its route,
// each frame as it is stepped, then the outcome, on the live stream's topics.
#include <sstream>
#include <string>

#include "engine/global/planning_map.hpp"
#include "engine/nav/simulation.hpp"
#include "server/foxglove/mcap_sink.hpp"
#include "server/foxglove/run_publisher.hpp"

namespace drift::foxglove {

class SimulationRecording {
 public:
  // Topics under /session/<session_id>/; dwa/candidates only when asked for.
  SimulationRecording(const std::string& session_id, const PlanningMap& map, const RobotParams& robot,
                      const Simulation& sim, bool candidates);
  void frame(const Frame& f);  // after each sim.step()
  std::string finish();        // the outcome, then the file's bytes

 private:
  const Simulation& sim_;
  std::ostringstream out_;  // before the sink, which writes its header into it
  McapSink sink_;
  RunPublisher publisher_;
};

}  // namespace drift::foxglove
