// The JSON request decoders of the REST routes: POST /api/v1/plan and /api/v1/simulate
// (whose bodies the WebSocket shares), through the bounded parser the server uses.
#include "engine/core/engine_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "server/app/api_error.hpp"
#include "server/codec/bounded_json.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/request_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const drift::codec::EngineBudget budget;
  try {
    const nlohmann::json body = drift::codec::parse_bounded_json(drift::fuzz::text_of(data, size));
    const drift::codec::JsonReader r(body, "");
    try {
      (void)drift::codec::plan_request_from(r, budget);
    } catch (const drift::EngineError&) {
    }
    try {
      (void)drift::codec::simulate_request_from(r, budget);
    } catch (const drift::EngineError&) {
    }
  } catch (const drift::EngineError&) {
  } catch (const drift::app::ApiError&) {
  }
  return 0;
}
