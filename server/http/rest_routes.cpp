// The route table: each route of the API with its handler and its summary. The router
// (rest_api.cpp) serves it and the OpenAPI document (openapi.cpp) lists it.
#include "server/http/rest_api.hpp"

namespace drift::http {

const std::vector<RouteSpec>& api_routes() {
  static const std::vector<RouteSpec> routes = {
      {"GET", "/api/v1/health", "Liveness and load: uptime, maps, jobs in flight, sessions.",
       &RestApi::health},
      {"GET", "/api/v1/openapi.json", "This document.",
       &RestApi::openapi},
      {"GET", "/api/v1/maps", "Every map: bundled (read-only) and uploaded.",
       &RestApi::list_maps},
      {"POST", "/api/v1/maps",
       "Upload a map, streamed to disk. ?name=ID&format=png|pgm with ?yaml=<the ROS YAML text> (or "
       "?resolution=&origin_x=&origin_y=&negate=) and the image as the body makes a map now (201); "
       "?format=pcd|ply[&resolution=M&up=auto|x|y|z|-x|-y|-z&level=N&max_slope=DEG&max_step=M&level_floor=0|1] "
       "with the cloud as the body starts an import job (202); the job's result holds the import report "
       "(stages, up axis, grades, levels, dropped points, warnings, a coarse ground height map).",
       &RestApi::upload_map},
      {"GET", "/api/v1/maps/{id}", "A map's metadata: size, resolution, origin, source, created, cell counts.",
       &RestApi::map_info},
      {"DELETE", "/api/v1/maps/{id}", "Delete an uploaded map (bundled maps are read-only: 403).",
       &RestApi::delete_map},
      {"GET", "/api/v1/maps/{id}/image", "The map as a PNG (map_saver colours: free 254, occupied 0, unknown 205).",
       &RestApi::map_image},
      {"GET", "/api/v1/maps/{id}/grid",
       "?format=yaml (default): the ROS YAML naming <id>.png; ?format=binary: 'DGRD', u32 version 1, u32 width, "
       "u32 height, f64 resolution, f64 origin x, f64 origin y (little-endian), then a byte a cell from the "
       "bottom row up: 0 free, 100 occupied, 255 unknown; ?format=width: the same with 'DWID' and a byte a "
       "cell holding the roadway width in 5 cm steps (0-254), 255 where the cell is not free.",
       &RestApi::map_grid},
      {"GET", "/api/v1/maps/{id}/graph",
       "The roadway graph: a GeoJSON-like FeatureCollection in the map's frame [m], a Point per junction and dead "
       "end (kind, clearance_m, edges) and a LineString per roadway segment between them (from, to, length_m, "
       "min_width_m, mean_width_m, min_clearance_m, width_profile_m every profile_step_m). 409 while an import is "
       "still writing the map.",
       &RestApi::map_graph},
      {"GET", "/api/v1/maps/{id}/tiles/{z}/{x}/{y}.png",
       "A tile of the map's image for a tiled view: 256 x 256 grey pixels (map_saver colours; narrower at the right "
       "and lower edges), x from the left and y from the top. Level z = levels - 1 (the map's tiles.levels) is a "
       "pixel a cell; each level below halves it, a pixel free when any of its cells is, else occupied when any is, "
       "else unknown; level 0 is the whole map in one tile. An ETag per map version and tile (If-None-Match: 304). "
       "404 for a tile outside the pyramid, 400 for a z, x or y that is not a whole number.",
       &RestApi::map_tile},
      {"GET", "/api/v1/jobs/{id}", "An import job: state (queued, running, done, failed, cancelled), stage, progress 0-1, "
                                   "and its result or error.",
       &RestApi::job},
      {"DELETE", "/api/v1/jobs/{id}", "Cancel a job; nothing of its map is kept.",
       &RestApi::job},
      {"POST", "/api/v1/plan", "Plan a route: improved A* then adaptive B-spline smoothing; the fields `drift plan` prints.",
       &RestApi::plan},
      {"POST", "/api/v1/simulate", "Run the fused planner (A* + smoothing + DWA) to the end: run metrics, and frames on request.",
       &RestApi::simulate},
      {"POST", "/api/v1/fits",
       "The clearance rule: may the robot's footprint stand at a pose, keeping its margin (at the heading given, or "
       "at which of 16 headings).",
       &RestApi::fits},
      {"POST", "/api/v1/demonstration",
       "The trainers' demonstrations placed on the route from start to goal: ore (half across the roadway), miner "
       "(walking the roadway towards the robot), vehicle (out of a side roadway at a junction, timed to meet it), "
       "blocked (wall to wall): the obstacles and agents to simulate with.",
       &RestApi::demonstration},
      {"GET", "/api/v1/runs/{id}.mcap",
       "A run recorded by POST /api/v1/simulate with \"record\": \"mcap\": an MCAP file of the Foxglove topics "
       "(docs/foxglove.md); the newest 32 runs are kept.",
       &RestApi::recorded_run},
      {"GET", "/api/v1/ws", "WebSocket upgrade: live planning and simulation (docs/ws_protocol.md).",
       &RestApi::websocket_only},
      {"GET", "/api/v1/foxglove",
       "WebSocket upgrade, subprotocol foxglove.websocket.v1: every live plan and simulation as Foxglove channels "
       "(docs/foxglove.md).",
       &RestApi::websocket_only},
      {"GET", "/metrics", "Prometheus text format: requests by route and status, latency histograms, jobs, sessions.",
       &RestApi::prometheus},
  };
  return routes;
}

}  // namespace drift::http
