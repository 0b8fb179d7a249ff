#pragma once
// What every REST route shares: the JSON replies, the one error boundary of a handler,
// bodies and query numbers read with their limits.
#include <nlohmann/json.hpp>

#include <string>

#include "server/app/api_error.hpp"
#include "server/codec/bounded_json.hpp"
#include "server/http/rest_api.hpp"

namespace drift::http {

// The handler's outcome as one reply; every error a handler throws becomes its JSON body
// (app::current_api_error, the one boundary).
template <class Fn>
void guarded(const Reply& reply, Fn fn) {
  try {
    fn();
  } catch (...) {
    const app::ApiError a = app::current_api_error();
    reply(error_response(a.status(), a.code(), a.what()));
  }
}

// The body as a JSON object within the limits; InvalidArgument otherwise.
nlohmann::json parse_body(const std::string& body, const codec::JsonLimits& limits);
// A number from the query, in [lo, hi]; fallback when absent; 400 when it is not one.
double query_number(const HttpTarget& t, const char* key, double fallback, double lo, double hi);

}  // namespace drift::http
