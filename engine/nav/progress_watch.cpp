#include "engine/nav/progress_watch.hpp"

#include <cmath>

namespace drift {

void ProgressWatch::restart(double remaining, double t) {
  best_remaining_ = remaining;
  best_remaining_time_ = t;
  no_admissible_since_ = -1.0;
}

bool ProgressWatch::update(bool admissible, double remaining, bool blocked_by_movers_standing, double t,
                           const FusionParams& f) {
  if (admissible) {
    no_admissible_since_ = -1.0;
  } else if (no_admissible_since_ < 0.0) {
    no_admissible_since_ = t;
  }
  if (remaining < best_remaining_ - f.progress_min) {
    best_remaining_ = remaining;
    best_remaining_time_ = t;
  }
  const bool for_movers = blocked_by_movers_standing && !stopping_;
  if (for_movers) {
    if (waiting_since_ < 0.0) waiting_since_ = t;
  } else {
    waiting_since_ = -1.0;
  }
  const bool waiting = waiting_since_ >= 0.0 && t - waiting_since_ < f.max_wait;
  if (waiting || (retry_at_ >= 0.0 && t < retry_at_)) {
    best_remaining_time_ = t;
    no_admissible_since_ = -1.0;
  }
  const bool stuck = (no_admissible_since_ >= 0.0 && t - no_admissible_since_ >= f.stuck_time) ||
                     t - best_remaining_time_ >= f.progress_window;
  if (stuck) stopping_ = true;
  return for_movers;
}

bool ProgressWatch::came_to_rest(double v, double w) {
  if (!stopping_ || std::abs(v) >= 1e-9 || std::abs(w) >= 1e-9) return false;
  stopping_ = false;
  waiting_since_ = -1.0;
  return true;
}

}  // namespace drift
