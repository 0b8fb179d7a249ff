#pragma once
// Walking along a polyline [m] by arc length.
#include <span>
#include <vector>

#include "engine/core/geometry.hpp"

namespace drift {

double route_length(std::span<const Point2> route);
// The point at arc length `arc` [m], clamped to the polyline's ends; {} for an empty one.
Point2 point_along(std::span<const Point2> route, double arc);
// Ramer-Douglas-Peucker: the fewest vertices of `route`, its ends kept, that leave no
// dropped vertex farther than `tolerance` [m] from the result.
std::vector<Point2> simplify_polyline(std::span<const Point2> route, double tolerance);

}  // namespace drift
