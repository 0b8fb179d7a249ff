#pragma once
// Agents: the people and vehicles that share a roadway with the robot. Each follows the
// roadways between its waypoints (it routes itself on the free map, never through rock or a
// static obstacle), keeps to a side, and behaves either as the worst case (non-reactive:
// it does not see the robot) or as people and drivers do (yielding: a miner stops when the
// robot is close ahead, a vehicle brakes to keep its headway).
#include <string>
#include <vector>

#include "engine/core/convex_polygon.hpp"
#include "engine/core/geometry.hpp"

namespace drift {

enum class AgentKind { Miner, Vehicle };
enum class AgentBehaviour { NonReactive, Yielding };
enum class AgentSide { Right, Left, Centre };

const char* to_string(AgentKind k);
const char* to_string(AgentBehaviour b);
const char* to_string(AgentSide s);

struct AgentSpec {
  int id = 0;
  AgentKind kind = AgentKind::Miner;
  std::vector<Point2> route;  // where it starts, then the waypoints it walks to in order [m]
  double speed = 1.2;         // cruising speed [m/s]: miners 0.5-1.5, vehicles up to 3
  AgentBehaviour behaviour = AgentBehaviour::NonReactive;
  AgentSide side = AgentSide::Right;
  double start_time = 0.0;    // it waits at its start until then [s]
  double radius = 0.35;       // miners: the person's circle [m]
  double length = 4.0;        // vehicles: the body along its heading [m]
  double width = 2.0;         // vehicles: across [m]
};

// The limits of a spec: 2 to 64 route points within 1e6 m, speeds for the kind, sizes, a
// start time; throws EngineError(InvalidArgument) naming the agent ("agents[2]: ...").
void validate(const AgentSpec& a, int index);

// Half the agent's width: the clearance it needs from walls [m].
double half_width(const AgentSpec& a);

// Where an agent is and what it looks like now, for frames and contact tests.
struct AgentState {
  int id = 0;
  AgentKind kind = AgentKind::Miner;
  Pose2 pose;
  double speed = 0.0;   // now [m/s]
  double radius = 0.0;  // miners
  double length = 0.0, width = 0.0;  // vehicles
  bool finished = false;  // at its last waypoint
};

// A vehicle's body at its pose (a rectangle about its centre).
ConvexPolygon vehicle_body(const AgentState& s);

}  // namespace drift
