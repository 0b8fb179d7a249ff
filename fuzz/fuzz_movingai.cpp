// The Moving AI map and scenario readers.
#include "engine/core/engine_error.hpp"
#include "engine/grid/movingai_io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(drift::fuzz::text_of(data, size));
  try {
    (void)drift::parse_movingai_map(text, 4'000'000);
  } catch (const drift::EngineError&) {
  }
  try {
    (void)drift::parse_movingai_scenarios(text);
  } catch (const drift::EngineError&) {
  }
  return 0;
}
