#include "engine/global/search_params.hpp"

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {

const char* to_string(WidthTerm t) {
  switch (t) {
    case WidthTerm::Off: return "off";
    case WidthTerm::InHeuristic: return "h";
    case WidthTerm::InCost: return "g";
  }
  return "off";
}

std::optional<WidthTerm> width_term_from_string(const std::string& name) {
  if (name == "off") return WidthTerm::Off;
  if (name == "h") return WidthTerm::InHeuristic;
  if (name == "g") return WidthTerm::InCost;
  return std::nullopt;
}

void SearchParams::validate() const {
  if (!std::isfinite(lambda) || lambda < 0.0 || lambda > 1000.0) {
    throw EngineError(ErrorCode::InvalidArgument, "lambda must be a number in [0, 1000]");
  }
  if (max_expansions < 0) {
    throw EngineError(ErrorCode::InvalidArgument, "max_expansions must be >= 0");
  }
  if (!std::isfinite(max_time_ms) || max_time_ms < 0.0) {
    throw EngineError(ErrorCode::InvalidArgument, "max_time_ms must be a finite number >= 0");
  }
  if (!(heuristic_weight >= 1.0 && heuristic_weight <= 2.0)) {
    throw EngineError(ErrorCode::InvalidArgument, "heuristic_weight must be in [1, 2]");
  }
  if (batch_size < 1 || batch_size > 1'000'000) {
    throw EngineError(ErrorCode::InvalidArgument, "batch_size must be in [1, 1000000]");
  }
}

}  // namespace drift
