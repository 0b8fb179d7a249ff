#include "engine/nav/run_recorder.hpp"

#include <algorithm>
#include <cmath>

namespace drift {

namespace {

constexpr double kFaultWindow = 0.5;  // a contact is the robot's fault if it moved this recently [s]

}  // namespace

void RunRecorder::drove(Point2 before, const RobotState& after, double deviation, double dt) {
  ++steps_;
  recent_.emplace_back(after.v, after.w);
  while (static_cast<double>(recent_.size()) * dt > kFaultWindow + 1e-9) recent_.pop_front();
  distance_ += std::hypot(after.pose.x - before.x, after.pose.y - before.y);
  w_sum_ += after.w;
  w_sq_ += after.w * after.w;
  if (steps_ > 1) w_var_ += std::abs(after.w - last_w_);
  last_w_ = after.w;
  dev_sum_ += deviation;
  dev_max_ = std::max(dev_max_, deviation);
}

bool RunRecorder::contacts(const std::vector<Movers::Gap>& gaps, const RobotState& state, double t) {
  bool at_fault = false;
  std::vector<int> now;
  for (const Movers::Gap& g : gaps) {
    min_gap_ = std::min(min_gap_, g.gap);
    if (g.gap > 0.0) continue;
    now.push_back(g.id);
    if (std::find(touching_.begin(), touching_.end(), g.id) != touching_.end()) continue;  // the same contact
    Contact c;
    c.t = t;
    c.id = g.id;
    c.robot_v = state.v;
    c.robot_w = state.w;
    c.mover_speed = g.speed;
    for (const auto& [v, w] : recent_) c.at_fault = c.at_fault || !at_rest(v, w);
    at_fault = at_fault || c.at_fault;
    contacts_.push_back(c);
  }
  touching_ = std::move(now);
  return at_fault;
}

void RunRecorder::fill(RunMetrics& m) const {
  m.distance_m = distance_;
  m.min_obstacle_distance_m = std::min(min_gap_, kGapCap);
  m.steps = steps_;
  if (steps_ > 0) {
    m.mean_deviation_m = dev_sum_ / steps_;
    m.max_deviation_m = dev_max_;
    const double mean_w = w_sum_ / steps_;
    m.w_std = std::sqrt(std::max(0.0, w_sq_ / steps_ - mean_w * mean_w));
    m.w_variation = w_var_;
    m.mean_speed = m.time_s > 0.0 ? distance_ / m.time_s : 0.0;
  }
  m.contacts = contacts_;
  for (const Contact& c : contacts_) (c.at_fault ? m.collisions_at_fault : m.collisions_not_at_fault) += 1;
  m.waited_s = waited_;
}

}  // namespace drift
