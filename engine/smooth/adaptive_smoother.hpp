#pragma once
// AdaptiveSmoother: the adaptive B-spline smoothing of paper 2.4.
//
// Contract: given a raw path [m] on a map, returns a dense path that starts and ends at the
// raw path's endpoints and, unless the report says FellBack or Unchanged, stays within
// d_max of the raw points and keeps the robot's disc clear of every non-free cell (exact
// check at every output point). Steps:
//  1. drop consecutive duplicate points; four points or fewer (or mode Off) -> Unchanged;
//  2. score the raw path (PathComplexity) and choose k = 3 / 4 / 5 for S below 1/3 / 2/3 /
//     above, and s = m sigma(S)^2 with sigma(S) = res (0.5 + 2.5 S), i.e. an RMS residual of
//     half a cell for the simplest paths to three cells for the most complex;
//  3. fit, sample every sample_spacing metres, check the deviation against d_max; if it is
//     exceeded halve s and refit (ReducedS);
//  4. check the robot's disc along the curve; where it collides, weight the raw points near
//     the collision four times more and shrink s, and refit (Repaired);
//  5. after max_refits fits with no curve passing, return the raw path (FellBack).
// d_max defaults to half the median spare clearance (clearance - robot radius) of the raw
// points, between one cell and 1 m: the curve never strays so far that it meets a wall
// the raw path kept clear of.
#include <span>
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/smooth/path_complexity.hpp"
#include "engine/smooth/smoothing_observer.hpp"
#include "engine/smooth/smoothing_params.hpp"

namespace drift {

enum class SmoothingBranch { Unchanged, Accepted, ReducedS, Repaired, FellBack };
const char* to_string(SmoothingBranch b);

struct SmoothingReport {
  SmoothingBranch branch = SmoothingBranch::Unchanged;
  int degree = 0;                  // k of the returned curve (0 when not smoothed)
  double s = 0.0;                  // s of the returned curve [m^2]
  double initial_s = 0.0;          // s chosen before any reduction [m^2]
  PathComplexity complexity;
  double max_deviation_m = 0.0;    // max_j min_i |C_j - P_i| of the returned path
  double d_max_m = 0.0;
  double residual = 0.0;           // sum_i w_i^2 |P_i - C(u_i)|^2 of the returned fit
  int fits = 0;                    // curves fitted
  int collisions = 0;              // fitted curves rejected for a collision
  std::vector<double> curvature;   // [1/m] signed, at each output point (0 when not smoothed)
};

struct SmoothedPath {
  std::vector<Point2> points;
  SmoothingReport report;
};

class AdaptiveSmoother {
 public:
  // grid and clearance describe the map as loaded and must outlive the smoother;
  // robot_radius [m] >= 0.
  AdaptiveSmoother(const OccupancyGrid& grid, const DistanceField& clearance, double robot_radius);
  AdaptiveSmoother(const OccupancyGrid&&, const DistanceField&, double) = delete;
  AdaptiveSmoother(const OccupancyGrid&, const DistanceField&&, double) = delete;

  // Throws EngineError(InvalidArgument) for non-finite points or bad parameters.
  SmoothedPath smooth(std::span<const Point2> raw, const SmoothingParams& params,
                      SmoothingObserver* observer = nullptr) const;

 private:
  const OccupancyGrid* grid_;
  const DistanceField* clearance_;
  double radius_;
};

}  // namespace drift
