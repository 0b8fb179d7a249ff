#pragma once
// The run's metrics as it goes: distance, deviation from the route, turning, the smallest
// gap to anything, time spent waiting for movers, and each contact with a mover with whose
// fault it was (the robot's when it moved in the last 0.5 s).
#include <deque>
#include <utility>
#include <vector>

#include "engine/local/dwa_planner.hpp"
#include "engine/nav/frame.hpp"
#include "engine/nav/movers.hpp"

namespace drift {

class RunRecorder {
 public:
  // Gaps beyond this do not matter, to the metrics or the contact test [m].
  static constexpr double kGapCap = 5.0;

  // One control period driven: from `before` to the state after it, `deviation` [m] off the
  // route there.
  void drove(Point2 before, const RobotState& after, double deviation, double dt);
  void waited(double dt) { waited_ += dt; }
  void gap(double g) { min_gap_ = std::min(min_gap_, g); }
  // The gaps to the movers now: records the smallest, and each new contact; returns true
  // when a new contact is the robot's fault.
  bool contacts(const std::vector<Movers::Gap>& gaps, const RobotState& state, double t);

  // The metrics recorded, into m (status, times and replans are the run's own).
  void fill(RunMetrics& m) const;

 private:
  int steps_ = 0;
  double distance_ = 0.0, min_gap_ = 1e9, dev_sum_ = 0.0, dev_max_ = 0.0;
  double w_sum_ = 0.0, w_sq_ = 0.0, w_var_ = 0.0, last_w_ = 0.0, waited_ = 0.0;
  std::deque<std::pair<double, double>> recent_;  // (v, w) of the last 0.5 s
  std::vector<int> touching_;                      // the movers touching now
  std::vector<Contact> contacts_;
};

}  // namespace drift
