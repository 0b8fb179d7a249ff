#pragma once
// The roadway graph as GeoJSON-like JSON: a FeatureCollection in the map's frame [m], a
// Point feature per node (id, kind junction | dead_end, clearance_m, edges) and a
// LineString feature per roadway segment (id, from, to, length_m, min_width_m,
// mean_width_m, min_clearance_m, width_profile_m every profile_step_m).
#include <nlohmann/json.hpp>

#include "engine/grid/roadway_graph.hpp"

namespace drift::codec {

nlohmann::json to_json(const RoadwayGraph& g, const RoadwayGraphParams& params);

}  // namespace drift::codec
