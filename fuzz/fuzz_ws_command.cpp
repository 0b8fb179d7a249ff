// The WebSocket command decoder, one text message at a time.
#include "engine/core/engine_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "server/ws/ws_command.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)drift::ws::decode_ws_command(drift::fuzz::text_of(data, size), {}, {});
  } catch (const drift::EngineError&) {
  }
  return 0;
}
