#pragma once
// Where a WebSocket session's jobs put their messages: the session's outgoing queue, from
// any thread. A job holds the session alive for as long as it runs.
#include <span>
#include <string>

#include "engine/core/geometry.hpp"
#include "server/app/api_error.hpp"
#include "server/codec/ws_messages.hpp"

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

// The failure being handled as the session's error message, with the code the REST API
// would give (app::current_api_error, the one boundary; call inside a catch block).
inline std::string current_error_message(const std::string& ref) {
  const app::ApiError a = app::current_api_error();
  return codec::error_message(ref, a.code(), a.what());
}

}  // namespace drift::ws
