#pragma once
// The kinematics of paper 3.1, one step of dt [s] at linear speed v [m/s] and angular
// speed w [rad/s]: x += v dt cos th, y += v dt sin th, th += w dt.
#include <cmath>

#include "engine/core/geometry.hpp"

namespace drift {

inline Pose2 advance(Pose2 p, double v, double w, double dt) {
  return {p.x + v * dt * std::cos(p.theta), p.y + v * dt * std::sin(p.theta), p.theta + w * dt};
}

}  // namespace drift
