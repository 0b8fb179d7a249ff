#include "server/foxglove/topic_messages.hpp"

#include <cmath>

#include "engine/agents/agent.hpp"
#include "engine/core/convex_polygon.hpp"
#include "engine/local/safety_layer.hpp"
#include "server/codec/base64.hpp"

namespace drift::foxglove {

namespace {

using nlohmann::json;

struct Rgba {
  double r, g, b, a;
};
constexpr Rgba kOpened{0.30, 0.80, 0.40, 0.6}, kClosed{0.55, 0.55, 0.60, 0.5}, kRaw{0.6, 0.6, 0.6, 1.0},
    kCandidate{0.25, 0.55, 1.0, 0.9}, kRejected{1.0, 0.55, 0.2, 0.9}, kResult{0.1, 0.85, 0.3, 1.0},
    kRobot{0.95, 0.75, 0.1, 0.8}, kMiner{1.0, 0.45, 0.1, 0.9}, kVehicle{0.85, 0.2, 0.2, 0.9},
    kMover{0.8, 0.3, 0.8, 0.9}, kStatic{0.5, 0.35, 0.25, 0.9}, kAdmissible{0.3, 0.7, 1.0, 0.35},
    kInadmissible{1.0, 0.3, 0.3, 0.25}, kChosen{0.1, 1.0, 0.4, 1.0};

json time_json(TimeNs t) { return {{"sec", t / 1'000'000'000ULL}, {"nsec", t % 1'000'000'000ULL}}; }
json color(Rgba c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }
json point(double x, double y, double z = 0.0) { return {{"x", x}, {"y", y}, {"z", z}}; }
json pose(double x, double y, double yaw, double z = 0.0) {
  return {{"position", point(x, y, z)},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}}};
}
json identity() { return pose(0, 0, 0); }

json entity(const std::string& id, const char* frame, TimeNs t) {
  return {{"timestamp", time_json(t)}, {"frame_id", frame},        {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},  // until replaced
          {"frame_locked", false},     {"metadata", json::array()}, {"arrows", json::array()},
          {"cubes", json::array()},    {"spheres", json::array()},  {"cylinders", json::array()},
          {"lines", json::array()},    {"triangles", json::array()}, {"texts", json::array()},
          {"models", json::array()}};
}

enum class LineType { Strip = 0, Loop = 1, List = 2 };

json line(LineType type, json points, Rgba c, double thickness) {
  return {{"type", static_cast<int>(type)}, {"pose", identity()},    {"thickness", thickness},
          {"scale_invariant", false},       {"points", std::move(points)}, {"color", color(c)},
          {"colors", json::array()},        {"indices", json::array()}};
}

// Drawn points to 0.1 mm: JSON prints the shortest text that reads back, so this halves
// the bytes of the line lists (the robot's pose and the routes keep every digit).
double drawn(double v) { return std::round(v * 1e4) / 1e4; }
json drawn_point(double x, double y, double z) { return point(drawn(x), drawn(y), z); }

json polyline_points(std::span<const Point2> pts, double z = 0.02) {
  json out = json::array();
  for (const Point2& p : pts) out.push_back(drawn_point(p.x, p.y, z));
  return out;
}

json scene_update(json entities, bool replace_all, TimeNs t) {
  json deletions = json::array();
  if (replace_all) deletions.push_back({{"timestamp", time_json(t)}, {"type", 1}, {"id", ""}});  // ALL
  return {{"deletions", std::move(deletions)}, {"entities", std::move(entities)}};
}

json cylinder(double x, double y, double radius, double height, Rgba c) {
  return {{"pose", pose(x, y, 0.0, height / 2)},
          {"size", point(2 * radius, 2 * radius, height)},
          {"bottom_scale", 1.0},
          {"top_scale", 1.0},
          {"color", color(c)}};
}

// Each cell as a short segment across it, as thick as the cell: a square seen from above.
void add_cells(json& points, std::span<const Cell> cells, const OccupancyGrid& grid) {
  const double half = grid.resolution() / 2;
  for (const Cell& c : cells) {
    const Point2 p = grid.centre_of(c);
    points.push_back(drawn_point(p.x - half, p.y, 0.01));
    points.push_back(drawn_point(p.x + half, p.y, 0.01));
  }
}

}  // namespace

TimeNs time_ns(double seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds)) return 0;
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

json grid_message(const PlanningMap& map, codec::GridLayer layer, TimeNs t) {
  const OccupancyGrid& g = map.grid();
  const std::string bytes = codec::grid_layer_bytes(map, layer);
  return {{"timestamp", time_json(t)},
          {"frame_id", "map"},
          {"pose", pose(g.origin().x, g.origin().y, 0.0)},
          {"column_count", g.width()},
          {"cell_size", {{"x", g.resolution()}, {"y", g.resolution()}}},
          {"row_stride", g.width()},
          {"cell_stride", 1},
          {"fields", {{{"name", layer == codec::GridLayer::Width ? "width_5cm" : "occupancy"}, {"offset", 0}, {"type", 1}}}},
          {"data", codec::base64_encode(bytes)}};
}

json poses_message(std::span<const Point2> path, TimeNs t) {
  json poses = json::array();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Point2 a = path[i], b = i + 1 < path.size() ? path[i + 1] : path[i];
    const Point2 from = i + 1 < path.size() ? a : (i > 0 ? path[i - 1] : a);
    const double yaw = std::atan2(b.y - from.y, b.x - from.x);
    poses.push_back(pose(a.x, a.y, std::isfinite(yaw) ? yaw : 0.0));
  }
  return {{"timestamp", time_json(t)}, {"frame_id", "map"}, {"poses", std::move(poses)}};
}

json search_message(std::span<const Cell> opened, std::span<const Cell> closed, const OccupancyGrid& grid, int batch,
                    TimeNs t) {
  json e = entity("search/" + std::to_string(batch), "map", t);
  json open_points = json::array(), closed_points = json::array();
  add_cells(open_points, opened, grid);
  add_cells(closed_points, closed, grid);
  if (!open_points.empty()) e["lines"].push_back(line(LineType::List, std::move(open_points), kOpened, grid.resolution()));
  if (!closed_points.empty())
    e["lines"].push_back(line(LineType::List, std::move(closed_points), kClosed, grid.resolution()));
  return scene_update(json::array({std::move(e)}), false, t);
}

json curve_message(std::span<const Point2> curve, CurveKind kind, TimeNs t) {
  const char* id = kind == CurveKind::Raw ? "smoothing/raw" : kind == CurveKind::Result ? "smoothing/result" : "smoothing/candidate";
  const Rgba c = kind == CurveKind::Raw ? kRaw : kind == CurveKind::Candidate ? kCandidate
                 : kind == CurveKind::Rejected ? kRejected : kResult;
  json e = entity(id, "map", t);
  e["lines"].push_back(line(LineType::Strip, polyline_points(curve), c, kind == CurveKind::Result ? 0.12 : 0.06));
  return scene_update(json::array({std::move(e)}), false, t);
}

json robot_transform(Pose2 p, TimeNs t) {
  const json q = pose(p.x, p.y, p.theta)["orientation"];
  return {{"timestamp", time_json(t)},
          {"parent_frame_id", "map"},
          {"child_frame_id", "base_link"},
          {"translation", point(p.x, p.y, 0.0)},
          {"rotation", q}};
}

json footprint_message(const Footprint& footprint, TimeNs t) {
  json e = entity("robot/footprint", "base_link", t);
  e["frame_locked"] = true;  // it moves with base_link
  if (footprint.is_circle()) {
    e["cylinders"].push_back(cylinder(0, 0, std::max(footprint.radius(), 0.01), 0.5, kRobot));
  } else {
    const auto v = footprint.body().vertices();
    e["lines"].push_back(line(LineType::Loop, polyline_points(v, 0.05), kRobot, 0.05));
  }
  return scene_update(json::array({std::move(e)}), true, t);
}

json agents_message(const Frame& f, std::span<const StaticObstacle> statics, TimeNs t) {
  json entities = json::array();
  for (const AgentState& a : f.agents) {
    json e = entity("agent/" + std::to_string(a.id), "map", t);
    if (a.kind == AgentKind::Vehicle) {
      e["cubes"].push_back({{"pose", pose(a.pose.x, a.pose.y, a.pose.theta, 1.0)},
                            {"size", point(a.length, a.width, 2.0)},
                            {"color", color(kVehicle)}});
    } else {
      e["cylinders"].push_back(cylinder(a.pose.x, a.pose.y, a.radius, 1.7, kMiner));
    }
    e["metadata"].push_back({{"key", "kind"}, {"value", a.kind == AgentKind::Vehicle ? "vehicle" : "miner"}});
    entities.push_back(std::move(e));
  }
  for (const ObstacleState& o : f.moving) {
    json e = entity("moving/" + std::to_string(o.id), "map", t);
    e["cylinders"].push_back(cylinder(o.position.x, o.position.y, o.radius, 1.0, kMover));
    entities.push_back(std::move(e));
  }
  for (const StaticObstacle& o : statics) {
    json e = entity("static/" + std::to_string(o.id), "map", t);
    if (o.is_polygon) {
      e["lines"].push_back(line(LineType::Loop, polyline_points(o.polygon, 0.05), kStatic, 0.08));
    } else {
      e["cylinders"].push_back(cylinder(o.centre.x, o.centre.y, o.radius, 1.0, kStatic));
    }
    entities.push_back(std::move(e));
  }
  return scene_update(std::move(entities), true, t);
}

json trajectories_message(std::span<const Trajectory> trajectories, const std::string& id, TimeNs t) {
  json e = entity(id, "map", t);
  const bool chosen = id == "dwa/chosen";
  for (const Trajectory& tr : trajectories) {
    if (tr.points.size() < 2) continue;
    const Rgba c = chosen ? kChosen : tr.admissible ? kAdmissible : kInadmissible;
    e["lines"].push_back(line(LineType::Strip, polyline_points(tr.points, 0.03), c, chosen ? 0.06 : 0.02));
  }
  return scene_update(json::array({std::move(e)}), false, t);
}

json state_message(const Frame& f) {
  return {{"t", f.t},
          {"step", std::max(0, f.step)},
          {"x", f.pose.x},
          {"y", f.pose.y},
          {"theta", f.pose.theta},
          {"v", f.v},
          {"w", f.w},
          {"gap", f.min_gap},
          {"ttc", f.ttc},
          {"safety", to_string(f.safety)},
          {"safety_level", static_cast<int>(f.safety)},
          {"admissible", f.admissible},
          {"status", to_string(f.status)}};
}

json log_message(LogLevel level, const std::string& text, TimeNs t) {
  return {{"timestamp", time_json(t)}, {"level", static_cast<int>(level)}, {"message", text},
          {"name", "drift"},           {"file", ""},                       {"line", 0}};
}

}  // namespace drift::foxglove
