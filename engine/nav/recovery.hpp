#pragma once
// Recovery: the manoeuvre a robot makes before the DWA takes over again, when its route
// starts behind it: turn on the spot towards the route, or, where the body has no room to
// turn, back up along its heading until it has (as Nav2's Spin and BackUp behaviours do).
// Also a turn round for a robot that has backed along its route for 2 m where it has room
// to turn (after giving way to a vehicle it may face the way it came, and the DWA would
// drive the rest of the route backwards, blind, at reversing speed).
// Every step is checked by the clearance rule; a step that would break it ends the
// manoeuvre.
#include <span>

#include "engine/core/geometry.hpp"
#include "engine/local/dwa_planner.hpp"
#include "engine/nav/start_manoeuvre.hpp"
#include "engine/robot/footprint_checker.hpp"
#include "engine/robot/robot_params.hpp"

namespace drift {

struct RecoveryCommand {
  double v = 0.0, w = 0.0;  // the speeds for this period [m/s, rad/s]
};

class Recovery {
 public:
  // Decides what, if anything, the robot at `state` must do to follow `route`.
  void start(const FootprintChecker& world, const RobotParams& robot, const RobotState& state,
             std::span<const Point2> route);
  // Each period, with the route still ahead of the robot: starts the turn round when due.
  void watch(const FootprintChecker& world, const RobotParams& robot, const RobotState& state,
             std::span<const Point2> ahead);
  bool active() const { return kind_ != StartManoeuvre::None; }
  StartManoeuvre kind() const { return kind_; }
  // This period's command; false (and the manoeuvre over) when it is done or its next step
  // would break the clearance rule.
  bool command(const FootprintChecker& world, const RobotParams& robot, const RobotState& state,
               std::span<const Point2> route, RecoveryCommand& out);
  void stop() { kind_ = StartManoeuvre::None; }

 private:
  StartManoeuvre kind_ = StartManoeuvre::None;
  double reversed_ = 0.0;   // [m]
  double backwards_ = 0.0;  // backed since the robot last went forward or stood [m]
};

}  // namespace drift
