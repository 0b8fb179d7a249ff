#pragma once
// Scenario: the inputs of one simulated run besides the map and the parameters.
#include <vector>

#include "engine/agents/agent.hpp"
#include "engine/core/geometry.hpp"
#include "engine/local/obstacles.hpp"

namespace drift {

struct Scenario {
  Pose2 start;                          // [m, m, rad]
  Point2 goal;                          // [m]
  std::vector<StaticObstacle> statics;  // present from t = 0, unknown to the first plan
  std::vector<MovingObstacle> moving;   // scripted: a velocity or waypoints, through anything
  std::vector<AgentSpec> agents;        // miners and vehicles that keep to the roadways
};

}  // namespace drift
