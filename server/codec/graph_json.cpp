#include "server/codec/graph_json.hpp"

#include <cmath>
#include <string>

namespace drift::codec {

using nlohmann::json;

namespace {

double cm(double v) { return std::round(v * 100.0) / 100.0; }  // a centimetre is plenty for a map
json point(Point2 p) { return json::array({cm(p.x), cm(p.y)}); }

}  // namespace

json to_json(const RoadwayGraph& g, const RoadwayGraphParams& params) {
  json features = json::array();
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const RoadwayNode& n = g.nodes[i];
    features.push_back({{"type", "Feature"},
                        {"id", std::string("n").append(std::to_string(i))},
                        {"geometry", {{"type", "Point"}, {"coordinates", point(n.at)}}},
                        {"properties",
                         {{"node", i}, {"kind", to_string(n.kind)}, {"clearance_m", cm(n.clearance_m)}, {"edges", n.edges}}}});
  }
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const RoadwayEdge& e = g.edges[i];
    json line = json::array(), profile = json::array();
    for (const Point2& p : e.line) line.push_back(point(p));
    for (const float w : e.width_profile_m) profile.push_back(cm(w));
    features.push_back({{"type", "Feature"},
                        {"id", std::string("e").append(std::to_string(i))},
                        {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                        {"properties",
                         {{"edge", i},
                          {"from", e.from},
                          {"to", e.to},
                          {"length_m", cm(e.length_m)},
                          {"min_width_m", cm(e.min_width_m)},
                          {"mean_width_m", cm(e.mean_width_m)},
                          {"min_clearance_m", cm(e.min_clearance_m)},
                          {"profile_step_m", params.profile_step_m},
                          {"width_profile_m", profile}}}});
  }
  return {{"type", "FeatureCollection"},
          {"junctions", g.count(RoadwayNodeKind::Junction)},
          {"dead_ends", g.count(RoadwayNodeKind::DeadEnd)},
          {"edges", g.edges.size()},
          {"features", features}};
}

}  // namespace drift::codec
