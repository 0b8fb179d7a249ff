#pragma once
// PathComplexity: the four features of a raw path that paper 2.4 scores to choose the
// spline's degree and smoothing factor, each normalised to [0, 1]:
//
//   L  length             min(1, length / L_ref)                     L_ref = 200 m
//   K  mean curvature     min(1, mean_i |turn_i| / ds_i / K_ref)     K_ref = 2 rad/m
//   F  fluctuation        min(1, rms distance of the points from their local trend, the
//                         chord from 1 m before to 1 m after) / F_ref  F_ref = 0.2 m
//   R  direction changes  min(1, direction changes per metre / R_ref)  R_ref = 5 /m
//
// where turn_i is the heading change at interior point i and ds_i the mean length of its
// two segments. The score is S = w1 L + w2 K + w3 F + w4 R with weights summing to 1.
#include <span>

#include "engine/core/geometry.hpp"

namespace drift {

struct ComplexityWeights {
  double length = 0.2;
  double curvature = 0.3;
  double fluctuation = 0.2;
  double direction_changes = 0.3;
  void validate() const;  // each >= 0, sum 1 within 1e-9; throws EngineError
};

struct PathComplexity {
  double length = 0.0;             // L, normalised
  double curvature = 0.0;          // K, normalised
  double fluctuation = 0.0;        // F, normalised
  double direction_changes = 0.0;  // R, normalised
  double score = 0.0;              // S
};

// points: finite, consecutive duplicates already removed. Fewer than 3 points score 0.
PathComplexity path_complexity(std::span<const Point2> points, const ComplexityWeights& weights);

}  // namespace drift
