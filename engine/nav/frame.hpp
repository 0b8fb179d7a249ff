#pragma once
// What a simulation step produces: one Frame per control period, and the run's metrics.
#include <string>
#include <vector>

#include "engine/agents/agent.hpp"
#include "engine/core/geometry.hpp"
#include "engine/local/dwa_planner.hpp"
#include "engine/local/safety_layer.hpp"

namespace drift {

enum class RunStatus { Running, Reached, Collided, Blocked, Timeout };
const char* to_string(RunStatus s);

struct ObstacleState {
  int id = 0;
  Point2 position;
  double radius = 0.0;
  bool sensed = false;  // within the robot's sensing range this step
};

struct Frame {
  int step = 0;
  double t = 0.0;                     // [s]
  Pose2 pose;
  double v = 0.0, w = 0.0;            // the command applied this step
  Trajectory chosen;
  std::vector<Trajectory> candidates; // bounded sample
  std::vector<ObstacleState> moving;  // scripted moving obstacles
  std::vector<AgentState> agents;     // miners and vehicles
  int sub_goal_index = 0;
  Point2 sub_goal;
  bool admissible = true;             // false: no velocity passed, braking
  bool path_blocked = false;          // the global path ahead is obstructed
  int path_version = 0;               // increments when the global path is replanned
  double min_gap = 0.0;               // the footprint to the nearest obstacle now [m]
  SafetyAction safety = SafetyAction::None;  // what the safety layer did to the DWA's command
  double ttc = 0.0;                   // the time to collision of the command passed on [s]
  RunStatus status = RunStatus::Running;
};

// A contact between the robot and a mover: the robot's fault when it moved in the last
// 0.5 s before it (|v| > 0.05 m/s or |w| > 0.1 rad/s).
struct Contact {
  double t = 0.0;            // [s]
  int id = 0;                // the mover's
  double robot_v = 0.0, robot_w = 0.0;  // [m/s, rad/s]
  double mover_speed = 0.0;  // [m/s]
  bool at_fault = false;
};

struct RunMetrics {
  RunStatus status = RunStatus::Running;
  std::string collided_with;          // "map", "static" or "moving" when collided
  double time_s = 0.0;                // simulated time at the end [s]
  double time_to_goal_s = 0.0;        // when reached, else 0
  double distance_m = 0.0;            // driven
  double min_obstacle_distance_m = 0.0;  // smallest gap between the robot's circle and anything
  double mean_deviation_m = 0.0;      // robot position to the global path
  double max_deviation_m = 0.0;
  double w_std = 0.0;                 // standard deviation of w [rad/s]
  double w_variation = 0.0;           // sum of |w_k - w_k-1| [rad/s]
  double mean_speed = 0.0;            // [m/s]
  int replans = 0;
  int steps = 0;
  int collisions_at_fault = 0;        // contacts with movers while the robot moved
  int collisions_not_at_fault = 0;    // movers walking into a robot standing still
  std::vector<Contact> contacts;
  double waited_s = 0.0;              // time spent standing for movers that blocked the way
};

}  // namespace drift
