#include "engine/nav/route_follower.hpp"

#include <algorithm>
#include <cmath>

namespace drift {

namespace {

constexpr std::size_t kProgressWindow = 80;  // route points searched ahead for the robot's projection

}  // namespace

void RouteFollower::set(std::vector<Point2> path) {
  path_ = std::move(path);
  arc_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i) arc_[i] = arc_[i - 1] + distance(path_[i - 1], path_[i]);
  progress_ = 0;
  field_ = LocalPathField();
  ++version_;
}

void RouteFollower::update(Point2 robot) {
  std::size_t best = progress_;
  double best_d = distance(path_[progress_], robot);
  for (std::size_t i = progress_ + 1; i < std::min(path_.size(), progress_ + kProgressWindow); ++i) {
    const double d = distance(path_[i], robot);
    if (d < best_d) best_d = d, best = i;
  }
  progress_ = best;
}

double RouteFollower::heading(std::size_t i) const {
  const Point2 a = path_[i > 0 ? i - 1 : i], b = path_[i + 1 < path_.size() ? i + 1 : i];
  return std::atan2(b.y - a.y, b.x - a.x);
}

double RouteFollower::remaining(Point2 robot) const { return arc_.back() - arc_[progress_] + distance(path_[progress_], robot); }

double RouteFollower::deviation(Point2 robot) const {
  double best = 1e18;
  const std::size_t lo = progress_ > kProgressWindow ? progress_ - kProgressWindow : 0;
  const std::size_t hi = std::min(path_.size(), progress_ + kProgressWindow);
  for (std::size_t i = lo; i < hi; ++i) best = std::min(best, distance(path_[i], robot));
  return best;
}

std::size_t RouteFollower::carrot(double lookahead, double limit, const std::function<bool(std::size_t)>& blocked) const {
  const double from = arc_[progress_];
  std::size_t i = progress_;
  while (i + 1 < path_.size() && arc_[i] < from + lookahead) ++i;
  while (i + 1 < path_.size() && arc_[i] < from + limit && blocked(i)) ++i;
  return i;
}

const LocalPathField& RouteFollower::field(Point2 robot, double half_size, double cell, double far) {
  if (field_.empty() || distance(field_.centre(), robot) > 0.5) field_.build(path_, robot, half_size, cell, far);
  return field_;
}

}  // namespace drift
