#pragma once
// JSON encodings of engine results, shared by the CLI and (later) the HTTP routes.
#include <nlohmann/json_fwd.hpp>

#include <string>

#include "engine/cloud/import_params.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/global/route_planner.hpp"
#include "engine/global/search_params.hpp"

namespace drift::codec {

// {"error": {"code", "message"}} as one line of text.
std::string error_json(const EngineError& e);

nlohmann::json to_json(const PathMetrics& m);
nlohmann::json to_json(const SearchCounters& c);
nlohmann::json to_json(const SearchParams& p);
nlohmann::json to_json(const PathShape& s);
nlohmann::json to_json(const SmoothingReport& r);
nlohmann::json to_json(const ImportReport& r);
// status, path [[x, y] m], length_m, cost, metrics, counters, shape; and when smoothing
// ran: smoothed_path [[x, y] m], smoothed_shape and smoothing (the report).
nlohmann::json to_json(const Route& r);

}  // namespace drift::codec
