#pragma once
// The topics of one Drift run (a plan or a simulation), live on /api/v1/foxglove and in
// MCAP recordings alike: `<prefix><suffix>`, the prefix "/session/<id>/".
#include <span>
#include <string>

#include "server/foxglove/foxglove_schemas.hpp"

namespace drift::foxglove {

enum class Topic {
  Map,             // foxglove.Grid: the cells, 0 free, 100 occupied, 255 unknown
  MapWidth,        // foxglove.Grid: the roadway width in 5 cm steps
  RouteRaw,        // foxglove.PosesInFrame: the search's cell path (plans)
  RouteSmoothed,   // foxglove.PosesInFrame: the route driven; again after each replan
  Search,          // foxglove.SceneUpdate: the cells opened and closed, batch by batch
  Smoothing,       // foxglove.SceneUpdate: the curves tried, and the result
  Robot,           // foxglove.FrameTransform: map -> base_link
  RobotFootprint,  // foxglove.SceneUpdate: the footprint in base_link
  Agents,          // foxglove.SceneUpdate: people, vehicles, obstacles
  DwaCandidates,   // foxglove.SceneUpdate: the sampled trajectories
  DwaChosen,       // foxglove.SceneUpdate: the trajectory driven
  State,           // drift.State
  Log,             // foxglove.Log: progress and the outcome
};

struct TopicInfo {
  const char* suffix;  // "map/width"
  Schema schema;
  bool latched;        // sent again to a client that subscribes later (the newest one)
};

const TopicInfo& topic_info(Topic t);
std::string topic_name(const std::string& prefix, Topic t);
std::string session_prefix(const std::string& session_id);  // "/session/<id>/"

// What each kind of run publishes.
std::span<const Topic> plan_topics();
// A simulation's sampled trajectories are many bytes a frame (about 90 % of a recording):
// live they cost nothing until someone subscribes; a recording has them when asked.
std::span<const Topic> simulation_topics(bool candidates = true);

}  // namespace drift::foxglove
