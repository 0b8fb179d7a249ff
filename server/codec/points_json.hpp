#pragma once
// The one encoding of points, for REST, WebSocket and the CLI: [x, y] and lists of them in
// metres, each coordinate rounded to a micrometre (far below anything a robot or a plot
// resolves, and half the bytes and encoding time of 17 digits).
#include <nlohmann/json.hpp>

#include <span>

#include "engine/core/geometry.hpp"

namespace drift::codec {

// v rounded to a millionth.
double micro(double v);
nlohmann::json point_json(Point2 p);
nlohmann::json points_json(std::span<const Point2> points);

}  // namespace drift::codec
