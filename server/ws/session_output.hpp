#pragma once
// Where a WebSocket session's jobs put their messages: the session's outgoing queue, from
// any thread. A job holds the session alive for as long as it runs.
#include <span>
#include <string>

#include "engine/core/geometry.hpp"

namespace drift::ws {

class SessionOutput {
 public:
  virtual void send(std::string text) = 0;
  // A search batch (binary, merged while the client is behind).
  virtual void send_search(std::span<const Cell> opened, std::span<const Cell> closed, int grid_width) = 0;
  // A simulation frame (the newest replaces one still waiting).
  virtual void send_frame(std::string text) = 0;

 protected:
  ~SessionOutput() = default;
};

}  // namespace drift::ws
