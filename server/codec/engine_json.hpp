#pragma once
// JSON encodings of engine results, shared by the CLI and (later) the HTTP routes.
#include <nlohmann/json.hpp>

#include <string>

#include "engine/cloud/import_params.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/global/search_params.hpp"

namespace drift::codec {

// {"error": {"code", "message"}} as one line of text, invalid UTF-8 replaced: the one error
// body of the CLI and the REST API.
std::string error_json(const std::string& code, const std::string& message);

nlohmann::json to_json(const PathMetrics& m);
nlohmann::json to_json(const SearchCounters& c);
nlohmann::json to_json(const SearchParams& p);
nlohmann::json to_json(const PathShape& s);
nlohmann::json to_json(const SmoothingReport& r);
nlohmann::json to_json(const ImportReport& r);
// status, path [[x, y] m], length_m, cost, metrics, counters, shape; and when smoothing
// ran: smoothed_path [[x, y] m], smoothed_shape and smoothing (the report).
nlohmann::json to_json(const Route& r);
// The same as to_json(r) with the fields of extra added, as text, written directly: the
// long lists (paths, curvature) cost a tenth of building them as JSON values. A reader
// gets exactly what to_json gives (keys in another order).
std::string route_text(const Route& r, const nlohmann::json& extra);

}  // namespace drift::codec
