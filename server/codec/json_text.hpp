#pragma once
// A JSON value as one line of text. A message may quote a file's or a request's bytes, so
// invalid UTF-8 is replaced (U+FFFD), never thrown on.
#include <nlohmann/json_fwd.hpp>

#include <string>

namespace drift::codec {

std::string json_text(const nlohmann::json& j);

}  // namespace drift::codec
