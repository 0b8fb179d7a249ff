#pragma once
// RouteFollower: the global route a run follows (paper 3.4) and where the robot is along it.
// The robot's progress is the nearest route point in a window ahead of the last; the DWA
// steers for a carrot that slides `lookahead` metres ahead of it, moved on past any point the
// footprint cannot stand on, so there is no sub-goal to switch and no dip in speed where one
// would be switched. It also keeps the local field of distances to the route that the DWA's
// deviation term looks up.
#include <functional>
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/local/local_path_field.hpp"

namespace drift {

class RouteFollower {
 public:
  void set(std::vector<Point2> path);  // a new route (a replan); counts a version
  void update(Point2 robot);           // moves the progress on

  const std::vector<Point2>& path() const { return path_; }
  std::size_t progress() const { return progress_; }
  double arc(std::size_t i) const { return arc_[i]; }
  double length() const { return arc_.back(); }
  int version() const { return version_; }
  double heading(std::size_t i) const;  // of the route at point i [rad]
  // The route still to go from the robot: its distance to the progress point and the rest.
  double remaining(Point2 robot) const;
  // The distance from the robot to the route near its progress [m].
  double deviation(Point2 robot) const;
  // The index of the carrot: the point `lookahead` metres ahead of the progress, or the first
  // after it where `blocked(i)` is false, up to `limit` metres ahead (then the end).
  std::size_t carrot(double lookahead, double limit, const std::function<bool(std::size_t)>& blocked) const;
  // The local distance field around the robot, rebuilt when it has moved half a metre.
  const LocalPathField& field(Point2 robot, double half_size, double cell, double far);

 private:
  std::vector<Point2> path_;
  std::vector<double> arc_;
  std::size_t progress_ = 0;
  int version_ = 0;
  LocalPathField field_;
};

}  // namespace drift
