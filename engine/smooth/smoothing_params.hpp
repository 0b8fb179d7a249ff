#pragma once
// Parameters of the adaptive B-spline smoother (paper 2.4), with defaults and units.
#include "engine/smooth/path_complexity.hpp"

namespace drift {

enum class SmoothingMode {
  Auto,    // degree and s chosen from the path's complexity score
  Off,     // the raw path is returned
  Manual,  // the given degree and s, still checked for deviation and collisions
};

struct SmoothingParams {
  SmoothingMode mode = SmoothingMode::Auto;
  int manual_degree = 3;          // k for Manual, 3..5
  double manual_s = 0.0;          // s for Manual [m^2]
  ComplexityWeights weights;
  double max_deviation_m = 0.0;   // d_max [m]; 0 = tied to the robot's clearance (see smoother)
  double sample_spacing_m = 0.0;  // spacing of the output curve [m]; 0 = the grid resolution
  int max_refits = 16;            // fits tried before falling back to the raw path

  void validate() const;  // throws EngineError(InvalidArgument) naming the field
};

}  // namespace drift
