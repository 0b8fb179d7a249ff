#pragma once
// SmoothingObserver: follows one smoothing run, for live display. Lifecycle: on_raw once,
// then on_candidate for every curve tried (in order, with whether it passed the deviation
// and collision checks), then on_result once with the path returned.
#include <span>

#include "engine/core/geometry.hpp"

namespace drift {

class SmoothingObserver {
 public:
  virtual ~SmoothingObserver() = default;
  virtual void on_raw(std::span<const Point2> raw) = 0;
  virtual void on_candidate(std::span<const Point2> curve, int degree, double s, bool within_deviation,
                            bool collision_free) = 0;
  virtual void on_result(std::span<const Point2> path, bool smoothed) = 0;
};

}  // namespace drift
