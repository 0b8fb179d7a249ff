#include "server/foxglove/foxglove_schemas.hpp"

#include <nlohmann/json.hpp>

namespace drift::foxglove {

namespace {

using nlohmann::json;

// Small builders, so each schema reads like the message it describes.
json object(const std::string& title, json properties) {
  json required = json::array();
  for (auto it = properties.begin(); it != properties.end(); ++it) required.push_back(it.key());
  return {{"type", "object"}, {"title", title}, {"properties", std::move(properties)}, {"required", std::move(required)}};
}
json number() { return {{"type", "number"}}; }
json integer(int min = 0) { return {{"type", "integer"}, {"minimum", min}}; }
json string() { return {{"type", "string"}}; }
json boolean() { return {{"type", "boolean"}}; }
json array_of(json item) { return {{"type", "array"}, {"items", std::move(item)}}; }
json enumeration(const std::string& title, int last) {
  return {{"title", title}, {"type", "integer"}, {"minimum", 0}, {"maximum", last}};
}

json time() {
  return {{"type", "object"},
          {"title", "time"},
          {"properties", {{"sec", integer()}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}},
          {"required", {"sec", "nsec"}}};
}
json vector2() { return object("foxglove.Vector2", {{"x", number()}, {"y", number()}}); }
json vector3() { return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json point3() { return object("foxglove.Point3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json quaternion() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
json pose() { return object("foxglove.Pose", {{"position", vector3()}, {"orientation", quaternion()}}); }
json color() {
  json unit = {{"type", "number"}, {"minimum", 0}, {"maximum", 1}};
  return object("foxglove.Color", {{"r", unit}, {"g", unit}, {"b", unit}, {"a", unit}});
}

json grid() {
  json field = object("foxglove.PackedElementField",
                      {{"name", string()}, {"offset", integer()}, {"type", enumeration("foxglove.NumericType", 8)}});
  return object("foxglove.Grid", {{"timestamp", time()},
                                  {"frame_id", string()},
                                  {"pose", pose()},
                                  {"column_count", integer()},
                                  {"cell_size", vector2()},
                                  {"row_stride", integer()},
                                  {"cell_stride", integer()},
                                  {"fields", array_of(field)},
                                  {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}});
}

json scene_update() {
  json line = object("foxglove.LinePrimitive", {{"type", enumeration("foxglove.LineType", 2)},
                                                {"pose", pose()},
                                                {"thickness", number()},
                                                {"scale_invariant", boolean()},
                                                {"points", array_of(point3())},
                                                {"color", color()},
                                                {"colors", array_of(color())},
                                                {"indices", array_of(integer())}});
  json cube = object("foxglove.CubePrimitive", {{"pose", pose()}, {"size", vector3()}, {"color", color()}});
  json cylinder = object("foxglove.CylinderPrimitive", {{"pose", pose()},
                                                        {"size", vector3()},
                                                        {"bottom_scale", number()},
                                                        {"top_scale", number()},
                                                        {"color", color()}});
  json text = object("foxglove.TextPrimitive", {{"pose", pose()},
                                                {"billboard", boolean()},
                                                {"font_size", number()},
                                                {"scale_invariant", boolean()},
                                                {"color", color()},
                                                {"text", string()}});
  json key_value = object("foxglove.KeyValuePair", {{"key", string()}, {"value", string()}});
  json duration = {{"type", "object"},
                   {"title", "duration"},
                   {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}},
                   {"required", {"sec", "nsec"}}};
  // Drift draws no arrows, spheres, triangles or models: those lists stay empty.
  json none = {{"type", "array"}, {"maxItems", 0}};
  json entity = object("foxglove.SceneEntity", {{"timestamp", time()},
                                                {"frame_id", string()},
                                                {"id", string()},
                                                {"lifetime", duration},
                                                {"frame_locked", boolean()},
                                                {"metadata", array_of(key_value)},
                                                {"arrows", none},
                                                {"cubes", array_of(cube)},
                                                {"spheres", none},
                                                {"cylinders", array_of(cylinder)},
                                                {"lines", array_of(line)},
                                                {"triangles", none},
                                                {"texts", array_of(text)},
                                                {"models", none}});
  json deletion = object("foxglove.SceneEntityDeletion",
                         {{"timestamp", time()}, {"type", enumeration("foxglove.SceneEntityDeletionType", 1)}, {"id", string()}});
  return object("foxglove.SceneUpdate", {{"deletions", array_of(deletion)}, {"entities", array_of(entity)}});
}

json poses_in_frame() {
  return object("foxglove.PosesInFrame", {{"timestamp", time()}, {"frame_id", string()}, {"poses", array_of(pose())}});
}

json frame_transform() {
  return object("foxglove.FrameTransform", {{"timestamp", time()},
                                            {"parent_frame_id", string()},
                                            {"child_frame_id", string()},
                                            {"translation", vector3()},
                                            {"rotation", quaternion()}});
}

json log() {
  return object("foxglove.Log", {{"timestamp", time()},
                                 {"level", enumeration("foxglove.LogLevel", 5)},
                                 {"message", string()},
                                 {"name", string()},
                                 {"file", string()},
                                 {"line", integer()}});
}

json state() {
  json s = object("drift.State", {{"t", number()},
                                  {"step", integer()},
                                  {"x", number()},
                                  {"y", number()},
                                  {"theta", number()},
                                  {"v", number()},
                                  {"w", number()},
                                  {"gap", number()},
                                  {"ttc", number()},
                                  {"safety", string()},
                                  {"safety_level", integer()},
                                  {"admissible", boolean()},
                                  {"status", string()}});
  s["description"] = "The robot's state each simulation step: time [s], pose [m, rad], command [m/s, rad/s], "
                     "gap to the nearest obstacle [m], time to collision [s], the safety layer's action";
  return s;
}

json with_dialect(json s) {
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return s;
}

}  // namespace

const char* schema_name(Schema s) {
  switch (s) {
    case Schema::Grid: return "foxglove.Grid";
    case Schema::SceneUpdate: return "foxglove.SceneUpdate";
    case Schema::PosesInFrame: return "foxglove.PosesInFrame";
    case Schema::FrameTransform: return "foxglove.FrameTransform";
    case Schema::Log: return "foxglove.Log";
    case Schema::State: return "drift.State";
  }
  return "";
}

const std::string& schema_text(Schema s) {
  static const std::string texts[] = {
      with_dialect(grid()).dump(),           with_dialect(scene_update()).dump(),    with_dialect(poses_in_frame()).dump(),
      with_dialect(frame_transform()).dump(), with_dialect(log()).dump(),           with_dialect(state()).dump()};
  return texts[static_cast<int>(s)];
}

}  // namespace drift::foxglove
