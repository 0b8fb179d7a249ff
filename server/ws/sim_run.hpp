#pragma once
// A simulation a WebSocket session drives (docs/ws_protocol.md, "Simulate"): what runs on
// the workers, under the run's mutex. The session paces it (sim_pacer.hpp).
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "engine/nav/simulation.hpp"
#include "server/codec/request_json.hpp"
#include "server/foxglove/foxglove_hub.hpp"
#include "server/foxglove/run_publisher.hpp"
#include "server/http/server_context.hpp"
#include "server/ws/session_output.hpp"
#include "server/ws/ws_command.hpp"

namespace drift::ws {

class SimRun {
 public:
  // Its Foxglove channels are advertised now, before the set-up, so a Foxglove client can
  // subscribe before the first frame.
  SimRun(http::ServerContext& ctx, const std::string& session_id, const codec::SimulateRequest& request,
         const std::string& ref);

  // On a worker: loads the planning map, sets the simulation up and sends "simulation".
  // Throws for bad input (an ApiError or EngineError); false when cancelled meanwhile.
  bool set_up(SessionOutput& out);
  // One step on a worker: sends the frame (and a replanned route first); returns the "done"
  // message when the run ended.
  std::optional<std::string> step(SessionOutput& out);
  // An obstacle or agent added, moved or removed; sends "obstacles", or the error.
  void edit(const WsCommand& c, SessionOutput& out);
  // The "done" of a run cancelled once set up, with its metrics so far.
  std::string cancelled_message();

  void cancel() { cancelled_ = true; }

 private:
  http::ServerContext& ctx_;
  const codec::SimulateRequest request_;
  const std::string ref_;
  std::mutex m_;
  std::atomic<bool> cancelled_{false};
  std::shared_ptr<const PlanningMap> map_;
  std::unique_ptr<Simulation> sim_;
  int path_version_ = 0;
  // Its Foxglove channels, for as long as it runs (the publisher is used under m_).
  std::unique_ptr<foxglove::HubSink> channels_;
  std::unique_ptr<foxglove::RunPublisher> foxglove_;
};

}  // namespace drift::ws
