#pragma once
// Parsing JSON text from outside with limits: a size cap and a nesting-depth cap, so a
// hostile body can neither exhaust memory nor the stack. Problems are EngineErrors:
// InvalidFormat for text that is not JSON, TooLarge past a limit.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string_view>

namespace drift::codec {

struct JsonLimits {
  std::size_t max_bytes = 1 << 20;
  int max_depth = 32;
};

nlohmann::json parse_bounded_json(std::string_view text, const JsonLimits& limits = {});

}  // namespace drift::codec
