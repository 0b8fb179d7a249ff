#include "server/codec/points_json.hpp"

#include <cmath>

namespace drift::codec {

double micro(double v) { return std::round(v * 1e6) / 1e6; }

nlohmann::json point_json(Point2 p) { return nlohmann::json::array({micro(p.x), micro(p.y)}); }

nlohmann::json points_json(std::span<const Point2> points) {
  nlohmann::json out = nlohmann::json::array();
  for (const Point2& p : points) out.push_back(point_json(p));
  return out;
}

}  // namespace drift::codec
