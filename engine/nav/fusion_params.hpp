#pragma once
// Parameters of the fusion of the global path with the DWA (paper 3.4) and of a simulated
// run, with defaults and units.
#include <cstdint>

#include "engine/global/search_params.hpp"
#include "engine/local/dwa_params.hpp"
#include "engine/local/prediction.hpp"
#include "engine/local/safety_layer.hpp"
#include "engine/robot/robot_params.hpp"
#include "engine/smooth/smoothing_params.hpp"

namespace drift {

struct FusionParams {
  double lookahead = 4.0;          // the carrot slides this far ahead along the route [m]: more
                                   // than a horizon's drive at v_max, so cruising stays best
  double goal_tolerance = 0.3;     // the run ends reached within this distance [m]
  double blocked_lookahead = 6.0;  // path length ahead checked for obstacles [m]
  double blocked_deviation_scale = 0.0;  // m is multiplied by this while the path ahead is blocked
  double stuck_time = 3.0;         // no admissible velocity this long -> replan [s]
  double progress_window = 15.0;   // and less than progress_min closer to the goal in [s]
  double progress_min = 0.5;       // [m]
  int max_replans = 5;             // then the robot waits on, unless the statics close the way
  double max_wait = 60.0;          // standing for movers that block the way at most this [s]
  double replan_retry = 5.0;       // a replan that failed for movers is tried again after [s]
  void validate() const;
};

// Where the robot's picture of the movers comes from.
enum class PredictionSource {
  Sensing,  // its own sightings within range and line of sight, extrapolated (the default)
  Oracle,   // the movers' true futures (for comparison)
};

struct SimulationParams {
  RobotParams robot;
  DwaParams dwa;
  FusionParams fusion;
  PredictionSource prediction = PredictionSource::Sensing;
  PredictionParams sensing;
  SafetyParams safety;
  SearchParams search = improved_search_params();
  SmoothingParams smoothing;
  double max_time = 600.0;         // the run ends timed out after this [s]
  int max_obstacles = 256;         // static + moving, at once
  void validate() const;           // throws EngineError(InvalidArgument)
};

}  // namespace drift
