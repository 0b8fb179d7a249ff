#pragma once
// SafetyLayer: between the DWA and the tracks, the last check of a command, as Nav2's
// Collision Monitor does, but with the movers predicted forward in time instead of frozen.
//
// Contract: the controller's target velocity (v, w) is rolled out as the DWA rolls it out
// (ramping to it at the acceleration limits, then held) over the horizon; its time to
// collision (TTC) is the first time the footprint meets a predicted disc or breaks the
// clearance rule (margin 0) against the world.
//
// Above the zones stands passive safety (Macek, Fraichard et al., "Towards safe vehicle
// navigation in dynamic urban scenarios", 2009: if a collision must happen, the robot is at
// rest): this period's command is passed on only if braking along its arc straight after it
// (at the chassis's emergency deceleration a_brake) brings the robot to rest at least
// stop_margin before any predicted contact, without touching the world, and leaves any
// moving mover it is already close to. For this check each mover's disc also grows by
// `spread` times its speed every second. Else the robot brakes, and a robot that stands
// stays standing until a command keeps the rule. Zones:
//  - stop:     TTC below the time to brake (a_brake) from the current speed plus stop_margin
//              (or the robot would be hit standing and the command does no better), or the
//              command not passively safe: brake;
//  - slow:     TTC below slow_ttc: the target speed is scaled down in proportion;
//  - approach: a mover nearer than approach_distance: |v| is held to approach_speed.
// A passively safe command whose TTC is longer than that of braking where the robot is
// (backing away from a vehicle closing in) is never blocked. The result is this period's
// command towards the target passed on, and its TTC.
#include <vector>

#include "engine/local/dwa_planner.hpp"
#include "engine/local/prediction.hpp"
#include "engine/robot/footprint_checker.hpp"
#include "engine/robot/robot_params.hpp"

namespace drift {

enum class SafetyAction { None, Approach, Slow, Stop };
const char* to_string(SafetyAction a);

struct SafetyParams {
  double horizon = 3.0;            // the command is rolled out this far [s]
  double stop_margin = 0.8;        // at rest this long before a predicted contact (the fault
                                   // rule's 0.5 s and room for the prediction) [s]
  double spread = 0.5;             // the passive-safety check grows a mover's disc by this
                                   // share of its speed each second (it may turn off its track) [-]
  double reach = 1.0;              // and checks the footprint against where each could be going any
                                   // way ahead at this share of its speed [-]
  double slow_ttc = 3.0;           // below it: slow down [s]
  double approach_distance = 1.5;  // a mover this near the footprint: approach speed [m]
  double approach_speed = 0.4;     // [m/s]
  double resume_after = 0.5;       // a robot stopped by the layer stands until commands have
                                   // kept the rule this long in a row, unless escaping [s]
  bool enabled = true;
  void validate() const;  // throws EngineError(InvalidArgument)
};

struct SafetyResult {
  SafetyAction action = SafetyAction::None;
  double ttc = 0.0;   // [s]; the horizon when nothing is met
  double v = 0.0, w = 0.0;  // the command passed on to the tracks
  bool escaping = false;    // the command lengthens the time to collision over braking
};

// The layer's memory from one period to the next: after a stop, the robot stands until the
// layer has passed commands for resume_after in a row (a vehicle that passed may turn back
// into the robot's roadway, a person may step back), unless the command escapes. One per run;
// give it the result the tracks get, once a period.
class ResumeHold {
 public:
  ResumeHold(const RobotParams& robot, const SafetyParams& params);
  SafetyResult apply(const RobotState& state, const SafetyResult& result);

 private:
  int needed_;        // periods
  int clear_ = 0;     // periods passed in a row since the last stop
  bool held_ = false; // standing after a stop
};

class SafetyLayer {
 public:
  SafetyLayer(const RobotParams& robot, const SafetyParams& params);
  // The target (v, w) as the controller chose it; the movers as it had them (at least
  // horizon / dt steps each).
  SafetyResult filter(const RobotState& state, double v, double w, const FootprintChecker& world,
                      const std::vector<PredictedDisc>& movers) const;
  // The time to collision of ramping to (v, w) from the state and holding it [s].
  double time_to_collision(const RobotState& state, double v, double w, const FootprintChecker& world,
                           const std::vector<PredictedDisc>& movers) const;
  // Passive safety: driving (v, w) for one period (the speeds this period, as the plant gets
  // them), then braking along the arc and standing, the robot is at rest stop_margin before
  // it meets a predicted mover, and never breaks the clearance rule (margin 0) on the way.
  bool passively_safe(const RobotState& state, double v, double w, const FootprintChecker& world,
                      const std::vector<PredictedDisc>& movers) const;

 private:
  RobotParams robot_;
  SafetyParams params_;
};

}  // namespace drift
