#pragma once
// One encoder per Foxglove message: engine values in, the JSON message of the topic's
// schema out (server/foxglove/foxglove_schemas.cpp). Frames: "map" is the planning map's
// frame, "base_link" the robot's (x forward, y left, the rotation centre at its origin).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "engine/global/planning_map.hpp"
#include "engine/local/dwa_planner.hpp"
#include "engine/local/obstacles.hpp"
#include "engine/nav/frame.hpp"
#include "engine/robot/footprint.hpp"
#include "server/codec/grid_bytes.hpp"

namespace drift::foxglove {

using TimeNs = std::uint64_t;
TimeNs time_ns(double seconds);  // negative or non-finite -> 0

enum class LogLevel { Info = 2, Warning = 3, Error = 4 };  // foxglove.LogLevel values

nlohmann::json grid_message(const PlanningMap& map, codec::GridLayer layer, TimeNs t);
// The poses along a path, each facing the next point.
nlohmann::json poses_message(std::span<const Point2> path, TimeNs t);
// One batch of the search as the entity "search/<batch>": opened cells green, closed grey.
nlohmann::json search_message(std::span<const Cell> opened, std::span<const Cell> closed, const OccupancyGrid& grid,
                              int batch, TimeNs t);
enum class CurveKind { Raw, Candidate, Rejected, Result };
// A smoothing curve as the entity "smoothing/<raw|candidate|result>" (each replaces the last).
nlohmann::json curve_message(std::span<const Point2> curve, CurveKind kind, TimeNs t);
nlohmann::json robot_transform(Pose2 pose, TimeNs t);
nlohmann::json footprint_message(const Footprint& footprint, TimeNs t);
// Everything that is not the robot, replacing the last update: people (cylinders),
// vehicles (boxes), scripted movers and static obstacles.
nlohmann::json agents_message(const Frame& frame, std::span<const StaticObstacle> statics, TimeNs t);
// Trajectories as lines of one entity ("dwa/candidates" or "dwa/chosen").
nlohmann::json trajectories_message(std::span<const Trajectory> trajectories, const std::string& entity, TimeNs t);
nlohmann::json state_message(const Frame& frame);
nlohmann::json log_message(LogLevel level, const std::string& text, TimeNs t);

}  // namespace drift::foxglove
