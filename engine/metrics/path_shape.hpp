#pragma once
// The shape of a path in metres (raw or smoothed), measured the same way for both so they
// compare: the polyline is resampled every `spacing` metres of arc length, and at each
// resampled vertex the heading change over the spacing gives a curvature.
#include <span>

#include "engine/core/geometry.hpp"

namespace drift {

struct PathShape {
  double length_m = 0.0;
  double max_curvature = 0.0;        // [rad/m], the largest heading change per metre
  double mean_abs_curvature = 0.0;   // [rad/m]
  int sharp_turns = 0;               // resampled vertices turning more than 10 degrees per metre
};

inline constexpr double kShapeSpacing = 0.5;  // [m]

PathShape measure_shape(std::span<const Point2> path, double spacing = kShapeSpacing);

}  // namespace drift
