#include "server/codec/robot_json.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <nlohmann/json.hpp>

#include "engine/core/engine_error.hpp"
#include "server/codec/points_json.hpp"

namespace drift::codec {

using nlohmann::json;

namespace {

// Engine validation names the problem after its own prefix ("footprint: ..."); the
// reader's path says where it was in the request instead.
template <class Make>
auto at_path(const JsonReader& r, Make make) {
  try {
    return make();
  } catch (const EngineError& e) {
    const std::string message = e.what();
    const auto colon = message.find(": ");
    throw EngineError(e.code(), r.path() + ": " + (colon == std::string::npos ? message : message.substr(colon + 2)));
  }
}

}  // namespace

Footprint footprint_from(const JsonReader& r) {
  const std::string type = r.string("type", 16);
  if (type == "rectangle") {
    r.only({"type", "length", "width", "offset"});
    const double length = r.number("length", -1e6, 1e6), width = r.number("width", -1e6, 1e6);
    const double offset = r.number_or("offset", 0.0, -1e6, 1e6);
    return at_path(r, [&] { return Footprint::rectangle(length, width, offset); });
  }
  if (type == "circle") {
    r.only({"type", "radius"});
    const double radius = r.number("radius", -1e6, 1e6);
    return at_path(r, [&] { return Footprint::circle(radius); });
  }
  if (type == "polygon") {
    r.only({"type", "points"});
    const std::vector<Point2> points = r.points("points", kMaxPolygonVertices);
    return at_path(r, [&] { return Footprint::polygon(points); });
  }
  throw EngineError(ErrorCode::InvalidArgument,
                    r.path() + ".type: must be rectangle, circle or polygon, got '" + type.substr(0, 32) + "'");
}

void robot_from(const JsonReader& r, RobotParams& b) {
  r.only({"footprint", "margin", "gauge", "track_speed_max", "slip", "plant_slip", "v_min", "v_max", "w_max", "a_v",
          "a_brake", "a_w", "dt"});
  if (r.has("footprint")) b.footprint = footprint_from(r.child("footprint"));
  b.margin = r.number_or("margin", b.margin, 0.0, 2.0);
  b.gauge = r.number_or("gauge", b.gauge, 0.01, 10.0);
  b.track_speed_max = r.number_or("track_speed_max", b.track_speed_max, 0.01, 30.0);
  b.slip = r.number_or("slip", b.slip, 1.0, 10.0);
  b.plant_slip = r.number_or("plant_slip", b.plant_slip, 1.0, 10.0);
  b.v_min = r.number_or("v_min", b.v_min, -20.0, 0.0);
  b.v_max = r.number_or("v_max", b.v_max, 0.01, 20.0);
  b.w_max = r.number_or("w_max", b.w_max, 0.01, 10.0);
  b.a_v = r.number_or("a_v", b.a_v, 0.01, 50.0);
  // Unless given, the emergency deceleration is at least the ordinary one.
  b.a_brake = r.number_or("a_brake", std::max(b.a_brake, b.a_v), 0.01, 50.0);
  b.a_w = r.number_or("a_w", b.a_w, 0.01, 50.0);
  b.dt = r.number_or("dt", b.dt, 0.01, 1.0);
  at_path(r, [&] {
    b.validate();
    return 0;
  });
}

json to_json(const Footprint& f) {
  switch (f.kind()) {
    case Footprint::Kind::Circle: return {{"type", "circle"}, {"radius", f.radius()}};
    case Footprint::Kind::Rectangle:
      return {{"type", "rectangle"}, {"length", f.length()}, {"width", f.width()}, {"offset", f.offset()}};
    case Footprint::Kind::Polygon: break;
  }
  return {{"type", "polygon"}, {"points", points_json(f.body().vertices())}};
}

json to_json(const RobotParams& b) {
  return {{"footprint", to_json(b.footprint)}, {"margin", b.margin},   {"gauge", b.gauge},
          {"track_speed_max", b.track_speed_max}, {"slip", b.slip}, {"plant_slip", b.plant_slip},
          {"v_min", b.v_min},   {"v_max", b.v_max},   {"w_max", b.w_max},
          {"a_v", b.a_v},       {"a_brake", b.a_brake}, {"a_w", b.a_w},     {"dt", b.dt}};
}

json fits_json(const FootprintChecker& checker, const RobotParams& robot, Pose2 pose, bool has_heading) {
  json j = {{"margin_m", robot.margin}, {"footprint", to_json(robot.footprint)}};
  if (has_heading) {
    j["fits"] = checker.fits(pose, robot.margin);
    j["gap_m"] = checker.gap(pose, 1.0);
    return j;
  }
  json headings = json::array();
  double best = 0.0;
  for (int k = 0; k < 16; ++k) {
    const double theta = -std::numbers::pi + 2.0 * std::numbers::pi * k / 16;
    const Pose2 at{pose.x, pose.y, theta};
    best = std::max(best, checker.gap(at, 1.0));
    if (checker.fits(at, robot.margin)) headings.push_back(theta);
  }
  j["fits"] = !headings.empty();
  j["gap_m"] = best;
  j["headings_rad"] = std::move(headings);
  return j;
}

}  // namespace drift::codec
