#pragma once
// A WebSocket session's plan job (docs/ws_protocol.md, "Plan"), on a worker: progress, the
// map's size, the search's batches, the smoothing's steps, then the result or an error, all
// also on the session's Foxglove channels for as long as it runs.
#include <string>

#include "engine/core/cancel_token.hpp"
#include "server/codec/request_json.hpp"
#include "server/http/server_context.hpp"
#include "server/ws/session_output.hpp"

namespace drift::ws {

// Runs the plan and returns its "done" message, which the session sends once it is free for
// the next job. Errors become error messages, never exceptions.
std::string run_plan(http::ServerContext& ctx, const std::string& session_id, const codec::PlanRequest& request,
                     const std::string& ref, const CancelToken& cancel, SessionOutput& out);

}  // namespace drift::ws
