#pragma once
// Whether a run is stuck: no admissible velocity for stuck_time, or no progress towards the
// goal for progress_window; standing for movers that block the way is waiting, not being
// stuck, for up to max_wait, and so is the time before a replan that failed for movers is
// tried again. Once stuck the robot brakes to a standstill, then replans.
#include "engine/nav/fusion_params.hpp"

namespace drift {

class ProgressWatch {
 public:
  // A route (new or replanned) with `remaining` metres to go, at time t.
  void restart(double remaining, double t);
  // One period at time t: whether a velocity was admissible, the metres left along the
  // route, and whether only movers block the way with the robot standing. Returns whether
  // the robot waited for movers this period.
  bool update(bool admissible, double remaining, bool blocked_by_movers_standing, double t, const FusionParams& f);
  // Braking because stuck.
  bool stopping() const { return stopping_; }
  // Stuck and come to a standstill (v, w): true once, when it is time to replan.
  bool came_to_rest(double v, double w);
  // A replan failed for movers: try again at t.
  void retry_at(double t) { retry_at_ = t; }

 private:
  bool stopping_ = false;
  double no_admissible_since_ = -1.0;
  double best_remaining_ = 0.0;
  double best_remaining_time_ = 0.0;
  double waiting_since_ = -1.0;  // standing for movers since [s]
  double retry_at_ = -1.0;
};

}  // namespace drift
