#include "experiments/route_tables.hpp"

#include <chrono>

#include "engine/metrics/path_metrics.hpp"
#include "engine/metrics/path_shape.hpp"

namespace drift::experiments {

namespace {

constexpr Heuristic kHeuristics[] = {Heuristic::Euclidean, Heuristic::Manhattan, Heuristic::Chebyshev,
                                     Heuristic::Octile};

HeuristicRow heuristic_row(const Route& r, const std::string& map, int pair, Heuristic h, Cell start, Cell goal) {
  HeuristicRow row;
  row.map = map;
  row.pair = pair;
  row.heuristic = to_string(h);
  row.start = start;
  row.goal = goal;
  row.found = r.search.status == SearchStatus::Found;
  row.time_ms = r.search.counters.time_ms;
  row.search_nodes = r.search.counters.opened;
  row.extended_nodes = r.search.counters.closed;
  row.length_m = r.search.length_m;
  row.inflection_points = r.metrics.inflection_points;
  return row;
}

SmoothingRow smoothing_row(const Route& r, const std::string& map, int pair, double time_ms) {
  const SmoothingReport& rep = r.smoothed.report;
  SmoothingRow row;
  row.map = map;
  row.pair = pair;
  row.branch = to_string(rep.branch);
  row.degree = rep.degree;
  row.s = rep.s;
  row.initial_s = rep.initial_s;
  row.score = rep.complexity.score;
  row.max_deviation_m = rep.max_deviation_m;
  row.d_max_m = rep.d_max_m;
  row.fits = rep.fits;
  row.collisions_avoided = rep.collisions;
  row.raw_max_curvature = r.raw_shape.max_curvature;
  row.smoothed_max_curvature = r.smoothed_shape.max_curvature;
  row.raw_mean_curvature = r.raw_shape.mean_abs_curvature;
  row.smoothed_mean_curvature = r.smoothed_shape.mean_abs_curvature;
  row.raw_sharp_turns = r.raw_shape.sharp_turns;
  row.smoothed_sharp_turns = r.smoothed_shape.sharp_turns;
  row.time_ms = time_ms;
  return row;
}

}  // namespace

const std::vector<AblationVariant>& ablation_variants() {
  static const std::vector<AblationVariant> v{
      {"classic", "classic A*", false, WidthTerm::Off, false},
      {"corner", "+ corner rule", true, WidthTerm::Off, false},
      {"corner+h", "+ width term in h", true, WidthTerm::InHeuristic, false},
      {kPaperVariant, "+ smoothing (the paper's method)", true, WidthTerm::InHeuristic, true},
      {"corner+g", "corner rule + width term in g", true, WidthTerm::InCost, false},
      {kImprovedVariant, "+ smoothing (Drift's default)", true, WidthTerm::InCost, true},
  };
  return v;
}

SearchParams classic_search(Heuristic h) {
  SearchParams p;
  p.heuristic = h;
  p.corner_rule = false;
  p.width_term = WidthTerm::Off;
  p.lambda = 0.0;
  return p;
}

RouteOptions variant_options(const AblationVariant& v) {
  RouteOptions o;
  o.search = classic_search(Heuristic::Octile);
  o.search.corner_rule = v.corner_rule;
  o.search.width_term = v.width_term;
  o.search.lambda = v.width_term == WidthTerm::Off ? 0.0 : kDefaultWidthLambda;
  o.smoothing.mode = v.smoothing ? SmoothingMode::Auto : SmoothingMode::Off;
  return o;
}

PairRows route_rows(RoutePlanner& planner, const std::string& map, int pair, Cell start, Cell goal,
                    bool keep_paths) {
  PairRows out;
  for (const Heuristic h : kHeuristics) {
    const Route r = planner.plan(start, goal, classic_search(h));
    out.heuristics.push_back(heuristic_row(r, map, pair, h, start, goal));
    if (keep_paths) out.heuristic_paths.push_back({to_string(h), r.path_m});
  }
  const PlanningMap& pm = planner.map();
  for (const AblationVariant& v : ablation_variants()) {
    const auto t0 = std::chrono::steady_clock::now();
    const Route r = planner.plan(start, goal, variant_options(v));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    AblationRow row;
    row.map = map;
    row.pair = pair;
    row.variant = v.id;
    row.found = r.search.status == SearchStatus::Found;
    row.smoothed = v.smoothing;
    row.time_ms = ms;
    const std::vector<Point2>& path = v.smoothing && row.found ? r.smoothed.points : r.path_m;
    const PathMetrics along = measure_polyline(path, pm.grid(), pm.clearance(), pm.roadway_width());
    const PathShape shape = v.smoothing && row.found ? r.smoothed_shape : r.raw_shape;
    row.length_m = along.length_m;
    row.inflection_points = r.metrics.inflection_points;
    row.sharp_turns = shape.sharp_turns;
    row.max_curvature = shape.max_curvature;
    row.min_clearance_m = along.min_clearance_m;
    row.mean_clearance_m = along.mean_clearance_m;
    row.mean_centre_offset_m = along.mean_centre_offset_m;
    row.corner_crossings = r.metrics.corner_crossings;
    out.ablation.push_back(row);
    if (keep_paths) out.ablation_paths.push_back({v.id, path});
    if (row.found && std::string(v.id) == kImprovedVariant) {
      out.smoothing = smoothing_row(r, map, pair, ms - r.search.counters.time_ms);
      out.has_smoothing = true;
    }
  }
  return out;
}

}  // namespace drift::experiments
