#include "server/codec/engine_json.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "server/codec/json_text.hpp"
#include "server/codec/points_json.hpp"

namespace drift::codec {

using nlohmann::json;

namespace {

// Long lists (curvature) in millionths, as points are (points_json.hpp).
json micro_list(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(micro(v));
  return out;
}

}  // namespace

std::string error_json(const std::string& code, const std::string& message) {
  return json_text({{"error", {{"code", code}, {"message", message}}}});
}


json to_json(const PathMetrics& m) {
  return {{"length_m", m.length_m},
          {"inflection_points", m.inflection_points},
          {"corner_crossings", m.corner_crossings},
          {"min_clearance_m", m.min_clearance_m},
          {"mean_clearance_m", m.mean_clearance_m},
          {"mean_centre_offset_m", m.mean_centre_offset_m},
          {"max_centre_offset_m", m.max_centre_offset_m}};
}

json to_json(const SearchCounters& c) {
  return {{"opened", c.opened}, {"closed", c.closed}, {"time_ms", c.time_ms}};
}

json to_json(const SearchParams& p) {
  return {{"heuristic", to_string(p.heuristic)},
          {"corner_rule", p.corner_rule},
          {"width_term", to_string(p.width_term)},
          {"lambda", p.lambda}};
}

json to_json(const PathShape& s) {
  return {{"length_m", s.length_m},
          {"max_curvature", s.max_curvature},
          {"mean_abs_curvature", s.mean_abs_curvature},
          {"sharp_turns", s.sharp_turns}};
}

json to_json(const SmoothingReport& r) {
  return {{"branch", to_string(r.branch)},
          {"degree", r.degree},
          {"s", r.s},
          {"initial_s", r.initial_s},
          {"score", r.complexity.score},
          {"features",
           {{"length", r.complexity.length},
            {"curvature", r.complexity.curvature},
            {"fluctuation", r.complexity.fluctuation},
            {"direction_changes", r.complexity.direction_changes}}},
          {"max_deviation_m", r.max_deviation_m},
          {"d_max_m", r.d_max_m},
          {"residual", r.residual},
          {"fits", r.fits},
          {"collisions", r.collisions},
          {"curvature", micro_list(r.curvature)}};
}

json to_json(const ImportReport& r) {
  json stages = json::array();
  for (const ImportStage& s : r.stages) stages.push_back({{"stage", s.name}, {"points", s.points}, {"ms", s.ms}});
  json levels = json::array();
  for (const ImportLevel& l : r.levels) levels.push_back({{"floor_m2", l.floor_m2}, {"z_min", l.z_min}, {"z_max", l.z_max}});
  json heights = json::array();
  for (float z : r.ground.z) heights.push_back(std::isnan(z) ? json(nullptr) : json(std::round(z * 100.0) / 100.0));
  return {{"stages", std::move(stages)},
          {"warnings", r.warnings},
          {"fields", r.fields},
          {"streamed", r.streamed},
          {"up_axis", r.up_axis},
          {"up_detected", r.up_detected},
          {"floor_plane", {r.floor_plane[0], r.floor_plane[1], r.floor_plane[2], r.floor_plane[3]}},
          {"floor_tilt_deg", r.floor_tilt_deg},
          {"levelled_tilt_deg", r.levelled_tilt_deg},
          {"dropped", {{"non_finite", r.non_finite_points},
                       {"out_of_range", r.out_of_range_points},
                       {"outside_crop", r.outside_crop_points},
                       {"isolated", r.isolated_points},
                       {"stray", r.stray_points}}},
          {"dense_box", {{"min", {r.dense_box[0], r.dense_box[1], r.dense_box[2]}}, {"max", {r.dense_box[3], r.dense_box[4], r.dense_box[5]}}}},
          {"voxel_m", r.voxel_m},
          {"point_spacing_m", r.point_spacing_m},
          {"evidence_radius_cells", r.evidence_radius_cells},
          {"wall_threshold", r.wall_threshold},
          {"speck_cells", r.speck_cells},
          {"passer_cells", r.passer_cells},
          {"raster_windows", r.raster_windows},
          {"grade_deg", {{"p50", r.grade_p50_deg}, {"p95", r.grade_p95_deg}, {"max", r.grade_max_deg}}},
          {"steep_patches", r.steep_patches},
          {"levels", std::move(levels)},
          {"level", r.level},
          {"floor_coverage", r.floor_coverage},
          {"ground", {{"cell_m", r.ground.cell},
                      {"origin", {r.ground.origin[0], r.ground.origin[1]}},
                      {"width", r.ground.width},
                      {"height", r.ground.height},
                      {"z", std::move(heights)}}},
          {"floor_points", r.floor_points},
          {"wall_points", r.wall_points},
          {"free_cells", r.free_cells},
          {"occupied_cells", r.occupied_cells},
          {"unknown_cells", r.unknown_cells},
          {"total_ms", r.total_ms}};
}

namespace {

json route_head(const Route& r) {
  json j = {{"status", to_string(r.search.status)},
            {"length_m", r.search.length_m},
            {"cost", r.search.cost},
            {"metrics", to_json(r.metrics)},
            {"shape", to_json(r.raw_shape)},
            {"counters", to_json(r.search.counters)}};
  if (!r.smoothed.points.empty()) j["smoothed_shape"] = to_json(r.smoothed_shape);
  return j;
}

// v rounded to a millionth, written the way a JSON reader reads back micro(v): integers,
// no exponent, no trailing zeros.
void append_micro(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  long long n = std::llround(v * 1e6);
  if (n < 0) {
    out += '-';
    n = -n;
  }
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, n / 1000000);
  out.append(buf, end);
  long long frac = n % 1000000;
  if (frac != 0) {
    char digits[7] = {'0', '0', '0', '0', '0', '0', '\0'};
    for (int i = 5; i >= 0; --i, frac /= 10) digits[i] = static_cast<char>('0' + frac % 10);
    int len = 6;
    while (digits[len - 1] == '0') --len;
    out += '.';
    out.append(digits, static_cast<std::size_t>(len));
  } else {
    out += ".0";
  }
}

void append_points(std::string& out, const std::vector<Point2>& points) {
  out += '[';
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i) out += ',';
    out += '[';
    append_micro(out, points[i].x);
    out += ',';
    append_micro(out, points[i].y);
    out += ']';
  }
  out += ']';
}

void append_values(std::string& out, const std::vector<double>& values) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    append_micro(out, values[i]);
  }
  out += ']';
}

}  // namespace

json to_json(const Route& r) {
  json j = route_head(r);
  j["path"] = points_json(r.path_m);
  if (!r.smoothed.points.empty()) {
    j["smoothed_path"] = points_json(r.smoothed.points);
    j["smoothing"] = to_json(r.smoothed.report);
  }
  return j;
}

std::string route_text(const Route& r, const json& extra) {
  json head = route_head(r);
  for (const auto& [k, v] : extra.items()) head[k] = v;
  std::string out = json_text(head);
  out.pop_back();  // the closing brace: the long lists follow
  out.reserve(out.size() + 24 * (r.path_m.size() + r.smoothed.points.size()) + 12 * r.smoothed.report.curvature.size());
  out += ",\"path\":";
  append_points(out, r.path_m);
  if (!r.smoothed.points.empty()) {
    out += ",\"smoothed_path\":";
    append_points(out, r.smoothed.points);
    json report = to_json(r.smoothed.report);
    report.erase("curvature");
    std::string rep = json_text(report);
    rep.pop_back();
    out += ",\"smoothing\":";
    out += rep;
    out += ",\"curvature\":";
    append_values(out, r.smoothed.report.curvature);
    out += '}';
  }
  out += '}';
  return out;
}

}  // namespace drift::codec
