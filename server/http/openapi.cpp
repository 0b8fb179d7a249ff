// The OpenAPI 3 document, built from the route table (rest_routes.cpp), so the two cannot
// drift apart.
#include <nlohmann/json.hpp>

#include "server/http/rest_api.hpp"

namespace drift::http {

using nlohmann::json;

namespace {

json error_schema() {
  return {{"type", "object"},
          {"required", {"error"}},
          {"properties",
           {{"error",
             {{"type", "object"},
              {"required", {"code", "message"}},
              {"properties", {{"code", {{"type", "string"}}}, {"message", {{"type", "string"}}}}}}}}}};
}

json point_schema() {
  return {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}};
}

json plan_options_schema() {
  return {{"type", "object"},
          {"additionalProperties", false},
          {"properties",
           {{"heuristic", {{"type", "string"}, {"enum", {"euclidean", "manhattan", "chebyshev", "octile"}}}},
            {"corner_rule", {{"type", "boolean"}}},
            {"width_term", {{"type", "string"}, {"enum", {"off", "h", "g"}}}},
            {"lambda", {{"type", "number"}, {"minimum", 0}}},
            {"smoothing",
             {{"oneOf",
               {{{"type", "string"}, {"enum", {"auto", "off"}}},
                {{"type", "object"},
                 {"properties", {{"k", {{"type", "integer"}}}, {"s", {{"type", "number"}}}}}}}}}},
            {"max_deviation", {{"type", "number"}}},
            {"max_expansions", {{"type", "integer"}}},
            {"max_time_ms", {{"type", "number"}}}}}};
}

json footprint_schema() {
  return {{"oneOf",
           {{{"type", "object"},
             {"required", {"type", "length", "width"}},
             {"additionalProperties", false},
             {"properties",
              {{"type", {{"type", "string"}, {"enum", {"rectangle"}}}},
               {"length", {{"type", "number"}, {"exclusiveMinimum", 0}, {"maximum", 20}}},
               {"width", {{"type", "number"}, {"exclusiveMinimum", 0}, {"maximum", 20}}},
               {"offset", {{"type", "number"}, {"description", "the rotation centre ahead of the centre [m]"}}}}}},
            {{"type", "object"},
             {"required", {"type", "radius"}},
             {"additionalProperties", false},
             {"properties",
              {{"type", {{"type", "string"}, {"enum", {"circle"}}}}, {"radius", {{"type", "number"}, {"minimum", 0}}}}}},
            {{"type", "object"},
             {"required", {"type", "points"}},
             {"additionalProperties", false},
             {"properties",
              {{"type", {{"type", "string"}, {"enum", {"polygon"}}}},
               {"points",
                {{"type", "array"},
                 {"minItems", 3},
                 {"maxItems", 16},
                 {"items", point_schema()},
                 {"description", "convex, in the body frame (x forward, y left, origin the rotation centre) [m]"}}}}}}}}};
}

// The chassis (server/codec/robot_json.hpp); every field optional.
json robot_schema() {
  json props = {{"footprint", footprint_schema()}};
  const char* numbers[] = {"margin", "gauge", "track_speed_max", "slip", "plant_slip", "v_min", "v_max", "w_max", "a_v", "a_brake", "a_w", "dt"};
  for (const char* n : numbers) props[n] = {{"type", "number"}};
  props["slip"]["minimum"] = 1;
  props["plant_slip"]["minimum"] = 1;
  props["v_min"]["maximum"] = 0;
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", std::move(props)}};
}

json pose_schema() {
  return {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 3},
          {"description", "[x, y] or [x, y, theta]: metres and radians"}};
}

json response(const char* description, const char* type = "application/json", json schema = {{"type", "object"}}) {
  return {{"description", description}, {"content", {{type, {{"schema", std::move(schema)}}}}}};
}

// A required JSON request body with its schema (and an example when given).
json json_body(json schema, json example = nullptr) {
  json media = {{"schema", std::move(schema)}};
  if (!example.is_null()) media["example"] = std::move(example);
  return {{"required", true}, {"content", {{"application/json", std::move(media)}}}};
}

json error_response_ref(const char* description) {
  return {{"description", description},
          {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Error"}}}}}}}};
}

}  // namespace

std::string openapi_document() {
  json paths = json::object();
  for (const RouteSpec& r : api_routes()) {
    std::string method = r.method;
    for (char& c : method) c = static_cast<char>(std::tolower(c));
    const std::string pattern = r.pattern;
    json op = {{"summary", r.summary}, {"responses", json::object()}};
    json& resp = op["responses"];
    resp["401"] = error_response_ref("A token is configured and the request lacks it.");
    if (pattern.find("{id}") != std::string::npos) {
      op["parameters"] = {{{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}, {"pattern", "^[A-Za-z0-9][A-Za-z0-9_-]{0,63}$"}}}}};
      resp["404"] = error_response_ref("No such map or job.");
    }
    if (pattern == "/api/v1/maps/{id}/tiles/{z}/{x}/{y}.png") {
      for (const char* name : {"z", "x", "y"})
        op["parameters"].push_back({{"name", name}, {"in", "path"}, {"required", true}, {"schema", {{"type", "integer"}, {"minimum", 0}}}});
      resp["200"] = response("The tile.", "image/png", {{"type", "string"}, {"format", "binary"}});
      resp["304"] = {{"description", "Not modified: the If-None-Match ETag is the tile's."}};
      resp["400"] = error_response_ref("z, x or y is not a whole number.");
      resp["409"] = error_response_ref("An import is still writing the map.");
    } else if (pattern == "/api/v1/maps/{id}/image") {
      resp["200"] = response("The map image.", "image/png", {{"type", "string"}, {"format", "binary"}});
    } else if (pattern == "/api/v1/maps/{id}/grid") {
      op["parameters"].push_back({{"name", "format"}, {"in", "query"}, {"schema", {{"type", "string"}, {"enum", {"yaml", "binary", "width"}}}}});
      resp["200"] = {{"description", "The grid."},
                     {"content", {{"application/yaml", {{"schema", {{"type", "string"}}}}},
                                  {"application/octet-stream", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}};
    } else if (pattern == "/metrics") {
      resp["200"] = response("Prometheus metrics.", "text/plain", {{"type", "string"}});
    } else if (pattern == "/api/v1/runs/{id}.mcap") {
      resp["200"] = response("The MCAP file.", "application/octet-stream", {{"type", "string"}, {"format", "binary"}});
      resp["404"] = error_response_ref("No such run (or no longer kept).");
    } else if (pattern == "/api/v1/ws" || pattern == "/api/v1/foxglove") {
      resp["101"] = {{"description", "Switching protocols to a WebSocket session."}};
      resp["403"] = error_response_ref("The Origin is not this server's.");
      resp["426"] = error_response_ref("Not an Upgrade request.");
    } else {
      resp["200"] = response("Success.");
    }
    if (pattern == "/api/v1/maps" && method == "post") {
      op["parameters"] = {
          {{"name", "name"}, {"in", "query"}, {"required", true}, {"schema", {{"type", "string"}}}},
          {{"name", "format"}, {"in", "query"}, {"required", true}, {"schema", {{"type", "string"}, {"enum", {"png", "pgm", "pcd", "ply"}}}}},
          {{"name", "yaml"}, {"in", "query"}, {"schema", {{"type", "string"}}}},
          {{"name", "resolution"}, {"in", "query"}, {"schema", {{"type", "number"}}}},
          {{"name", "origin_x"}, {"in", "query"}, {"schema", {{"type", "number"}}}},
          {{"name", "origin_y"}, {"in", "query"}, {"schema", {{"type", "number"}}}},
          {{"name", "negate"}, {"in", "query"}, {"schema", {{"type", "integer"}, {"enum", {0, 1}}}}},
          {{"name", "up"}, {"in", "query"}, {"schema", {{"type", "string"}, {"enum", {"auto", "x", "y", "z", "-x", "-y", "-z"}}}}},
          {{"name", "level"}, {"in", "query"}, {"schema", {{"type", "integer"}, {"minimum", -1}}}},
          {{"name", "max_slope"}, {"in", "query"}, {"schema", {{"type", "number"}}}},
          {{"name", "max_step"}, {"in", "query"}, {"schema", {{"type", "number"}}}},
          {{"name", "level_floor"}, {"in", "query"}, {"schema", {{"type", "integer"}, {"enum", {0, 1}}}}}};
      op["requestBody"] = {{"required", true},
                           {"content", {{"application/octet-stream", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}};
      resp.erase("200");
      resp["201"] = response("The map was stored.");
      resp["202"] = response("The cloud import job started; follow it at Location.");
      resp["409"] = error_response_ref("A map of that name exists.");
      resp["413"] = error_response_ref("The upload is over the server's limit.");
    }
    if (pattern == "/api/v1/maps/{id}" && method == "delete") resp["403"] = error_response_ref("The map is bundled.");
    if (pattern == "/api/v1/plan") {
      op["requestBody"] = json_body(
          {{"type", "object"},
           {"required", {"map", "start", "goal"}},
           {"additionalProperties", false},
           {"properties",
            {{"map", {{"type", "string"}}}, {"start", pose_schema()}, {"goal", point_schema()},
             {"options", plan_options_schema()}, {"robot", robot_schema()}}}},
          {{"map", "demo"},
           {"start", {4, 11.5}},
           {"goal", {76, 31.5}},
           {"options", {{"width_term", "g"}}},
           {"robot", {{"footprint", {{"type", "rectangle"}, {"length", 1.0}, {"width", 0.6}}}}}});
      resp["400"] = error_response_ref("Malformed JSON, a bad field, or a start or goal outside the map or in a wall.");
      resp["422"] = error_response_ref("No path, or the search reached its budget.");
      resp["503"] = error_response_ref("Too many jobs at once.");
    }
    if (pattern == "/api/v1/simulate") {
      op["requestBody"] = json_body(
          {{"type", "object"},
           {"required", {"map", "start", "goal"}},
           {"properties",
            {{"map", {{"type", "string"}}},
             {"start", pose_schema()},
             {"goal", point_schema()},
             {"obstacles",
              {{"type", "object"},
               {"description", "{static: [circle | polygon], moving: [velocity | waypoints], agents: [agent]}"},
               {"properties",
                {{"agents",
                  {{"type", "array"},
                   {"items",
                    {{"type", "object"},
                     {"required", {"kind", "route", "speed"}},
                     {"additionalProperties", false},
                     {"properties",
                      {{"id", {{"type", "integer"}, {"minimum", 1}}},
                       {"kind", {{"type", "string"}, {"enum", {"miner", "vehicle"}}}},
                       {"route", {{"type", "array"}, {"minItems", 2}, {"maxItems", 64}, {"items", point_schema()}}},
                       {"speed", {{"type", "number"}, {"exclusiveMinimum", 0}, {"maximum", 10}}},
                       {"behaviour", {{"type", "string"}, {"enum", {"non_reactive", "yielding"}}}},
                       {"side", {{"type", "string"}, {"enum", {"right", "left", "centre"}}}},
                       {"start_time", {{"type", "number"}, {"minimum", 0}}},
                       {"radius", {{"type", "number"}}},
                       {"length", {{"type", "number"}}},
                       {"width", {{"type", "number"}}}}}}}}}}}}},
             {"options",
              {{"type", "object"},
               {"description", "robot, dwa, mode (classic | improved), predict, prediction (sensing | oracle), "
                               "safety {enabled, stop_margin, spread, reach, resume_after, slow_ttc, approach_distance, approach_speed}, max_time"},
               {"properties", {{"robot", robot_schema()}}}}},
             {"frames", {{"type", "boolean"}}},
             {"candidates", {{"type", "boolean"}}}}}});
      resp["400"] = error_response_ref("Malformed JSON or a bad field.");
      resp["503"] = error_response_ref("Too many jobs at once.");
    }
    if (pattern == "/api/v1/demonstration") {
      op["requestBody"] = json_body({{"type", "object"},
                                     {"required", {"map", "start", "goal", "kind"}},
                                     {"additionalProperties", false},
                                     {"properties",
                                      {{"map", {{"type", "string"}}},
                                       {"start", pose_schema()},
                                       {"goal", point_schema()},
                                       {"kind", {{"type", "string"}, {"enum", {"ore", "miner", "vehicle", "blocked"}}}},
                                       {"robot", robot_schema()}}}},
                                    {{"map", "demo"}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}, {"kind", "miner"}});
      resp["400"] = error_response_ref("Malformed JSON or a bad field.");
      resp["422"] = error_response_ref("No route from the start to the goal.");
    }
    if (pattern == "/api/v1/fits") {
      op["requestBody"] = json_body({{"type", "object"},
                                     {"required", {"map", "pose"}},
                                     {"additionalProperties", false},
                                     {"properties", {{"map", {{"type", "string"}}}, {"pose", pose_schema()}, {"robot", robot_schema()}}}},
                                    {{"map", "demo"}, {"pose", {4, 11.5, 0}}});
      resp["400"] = error_response_ref("Malformed JSON or a bad field.");
    }
    if (method == "post" && pattern != "/api/v1/maps") resp["413"] = error_response_ref("The body is over the limit.");
    paths[pattern][method] = std::move(op);
  }
  const json doc = {{"openapi", "3.0.3"},
                    {"info",
                     {{"title", "Drift"},
                      {"version", "1.0.0"},
                      {"description",
                       "Path planning and simulation for tracked robots in mine roadways. Coordinates are metres in the "
                       "map frame. With a token configured, send Authorization: Bearer <token>."}}},
                    {"components",
                     {{"schemas", {{"Error", error_schema()}}},
                      {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}},
                    {"security", {{{"bearer", json::array()}}}},
                    {"paths", paths}};
  return doc.dump(2);
}

}  // namespace drift::http
