#include "server/http/rest_support.hpp"

#include "engine/core/engine_error.hpp"
#include "engine/core/number_text.hpp"
#include "server/codec/engine_json.hpp"

namespace drift::http {

using nlohmann::json;

ApiResponse json_response(int status, const std::string& body) {
  ApiResponse r;
  r.status = status;
  r.body = body;
  return r;
}

ApiResponse error_response(int status, const std::string& code, const std::string& message) {
  return json_response(status, codec::error_json(code, message));
}

json parse_body(const std::string& body, const codec::JsonLimits& limits) {
  const json j = codec::parse_bounded_json(body, limits);
  if (!j.is_object()) throw EngineError(ErrorCode::InvalidArgument, "body: must be a JSON object");
  return j;
}

double query_number(const HttpTarget& t, const char* key, double fallback, double lo, double hi) {
  const auto v = t.param(key);
  if (!v) return fallback;
  const std::optional<double> d = parse_number(*v);
  if (!d || *d < lo || *d > hi) {
    throw app::ApiError(400, "invalid_argument", std::string("query parameter '") + key + "' must be a number in [" +
                                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return *d;
}

}  // namespace drift::http
