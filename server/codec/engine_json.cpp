#include "server/codec/engine_json.hpp"

#include <nlohmann/json.hpp>

namespace drift::codec {

using nlohmann::json;

json to_json(const PathMetrics& m) {
  return {{"length_m", m.length_m},
          {"inflection_points", m.inflection_points},
          {"corner_crossings", m.corner_crossings},
          {"min_clearance_m", m.min_clearance_m},
          {"mean_clearance_m", m.mean_clearance_m},
          {"mean_centre_offset_m", m.mean_centre_offset_m},
          {"max_centre_offset_m", m.max_centre_offset_m}};
}

json to_json(const SearchCounters& c) {
  return {{"opened", c.opened}, {"closed", c.closed}, {"time_ms", c.time_ms}};
}

json to_json(const SearchParams& p) {
  return {{"heuristic", to_string(p.heuristic)},
          {"corner_rule", p.corner_rule},
          {"width_term", to_string(p.width_term)},
          {"lambda", p.lambda}};
}

json to_json(const Route& r) {
  json path = json::array();
  for (const Point2& p : r.path_m) path.push_back({p.x, p.y});
  return {{"status", to_string(r.search.status)},
          {"path", std::move(path)},
          {"length_m", r.search.length_m},
          {"cost", r.search.cost},
          {"metrics", to_json(r.metrics)},
          {"counters", to_json(r.search.counters)}};
}

}  // namespace drift::codec
