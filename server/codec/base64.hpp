#pragma once
// Standard base64 (RFC 4648, with padding): how JSON messages carry bytes (foxglove.Grid).
#include <string>
#include <string_view>

namespace drift::codec {

std::string base64_encode(std::string_view bytes);

}  // namespace drift::codec
