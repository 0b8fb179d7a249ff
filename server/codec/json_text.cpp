#include "server/codec/json_text.hpp"

#include <nlohmann/json.hpp>

namespace drift::codec {

std::string json_text(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace drift::codec
