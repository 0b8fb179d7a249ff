#include "server/codec/bounded_json.hpp"

#include <string>

#include "engine/core/engine_error.hpp"

namespace drift::codec {

using nlohmann::json;

json parse_bounded_json(std::string_view text, const JsonLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw EngineError(ErrorCode::TooLarge, "JSON body of " + std::to_string(text.size()) + " bytes is over the limit of " +
                                               std::to_string(limits.max_bytes));
  }
  const int max_depth = limits.max_depth;
  const json::parser_callback_t depth_check = [max_depth](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) && depth >= max_depth) {
      throw EngineError(ErrorCode::TooLarge, "JSON nested deeper than " + std::to_string(max_depth) + " levels");
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), depth_check);
  } catch (const json::exception& e) {
    // nlohmann's message names the byte offset and what it expected; never the body itself.
    throw EngineError(ErrorCode::InvalidFormat, std::string("malformed JSON: ") + e.what());
  }
}

}  // namespace drift::codec
