#include "server/foxglove/topics.hpp"

namespace drift::foxglove {

namespace {

constexpr TopicInfo kTopics[] = {
    {"map", Schema::Grid, true},
    {"map/width", Schema::Grid, true},
    {"route/raw", Schema::PosesInFrame, true},
    {"route/smoothed", Schema::PosesInFrame, true},
    {"search", Schema::SceneUpdate, false},
    {"smoothing", Schema::SceneUpdate, false},
    {"robot", Schema::FrameTransform, false},
    {"robot/footprint", Schema::SceneUpdate, true},
    {"agents", Schema::SceneUpdate, false},
    {"dwa/candidates", Schema::SceneUpdate, false},
    {"dwa/chosen", Schema::SceneUpdate, false},
    {"state", Schema::State, false},
    {"log", Schema::Log, false},
};

constexpr Topic kPlan[] = {Topic::Map, Topic::MapWidth, Topic::RouteRaw, Topic::RouteSmoothed,
                           Topic::Search, Topic::Smoothing, Topic::Log};
constexpr Topic kSimulation[] = {Topic::Map,       Topic::MapWidth,  Topic::RouteSmoothed, Topic::Robot,
                                 Topic::RobotFootprint, Topic::Agents, Topic::DwaChosen,     Topic::State,
                                 Topic::Log,       Topic::DwaCandidates};

}  // namespace

const TopicInfo& topic_info(Topic t) { return kTopics[static_cast<int>(t)]; }

std::string topic_name(const std::string& prefix, Topic t) { return prefix + topic_info(t).suffix; }

std::string session_prefix(const std::string& session_id) { return "/session/" + session_id + "/"; }

std::span<const Topic> plan_topics() { return kPlan; }
std::span<const Topic> simulation_topics(bool candidates) {
  return std::span<const Topic>(kSimulation).first(std::size(kSimulation) - (candidates ? 0 : 1));  // candidates last
}

}  // namespace drift::foxglove
