#include "experiments/report_summary.hpp"

#include <algorithm>
#include <cmath>

#include "experiments/paper_claims.hpp"
#include "experiments/route_tables.hpp"
#include "engine/nav/fusion_params.hpp"

namespace drift::experiments {

Spread spread_of(std::vector<double> v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (const double x : v) sum += x;
  s.mean = sum / s.n;
  double sq = 0.0;
  for (const double x : v) sq += (x - s.mean) * (x - s.mean);
  s.sd = s.n > 1 ? std::sqrt(sq / (s.n - 1)) : 0.0;
  s.min = v.front();
  s.max = v.back();
  s.median = s.n % 2 ? v[s.n / 2] : 0.5 * (v[s.n / 2 - 1] + v[s.n / 2]);
  return s;
}

namespace {

template <class Row, class Get>
Spread spread(const std::vector<const Row*>& rows, Get get) {
  std::vector<double> v;
  v.reserve(rows.size());
  for (const Row* r : rows) v.push_back(static_cast<double>(get(*r)));
  return spread_of(std::move(v));
}

std::vector<HeuristicSummary> heuristic_summaries(const ExperimentResults& res) {
  std::vector<HeuristicSummary> out;
  for (const ExperimentMap& m : res.maps) {
    for (const char* h : {"euclidean", "manhattan", "chebyshev", "octile"}) {
      HeuristicSummary s;
      s.map = m.name;
      s.heuristic = h;
      std::vector<const HeuristicRow*> found;
      for (const HeuristicRow& r : res.heuristics) {
        if (r.map != m.name || r.heuristic != h) continue;
        if (r.pair < 0) {
          s.showcase = r;
          continue;
        }
        ++s.pairs;
        if (r.found) found.push_back(&r);
      }
      s.found = static_cast<int>(found.size());
      s.time_ms = spread(found, [](const HeuristicRow& r) { return r.time_ms; });
      s.search_nodes = spread(found, [](const HeuristicRow& r) { return r.search_nodes; });
      s.extended_nodes = spread(found, [](const HeuristicRow& r) { return r.extended_nodes; });
      s.length_m = spread(found, [](const HeuristicRow& r) { return r.length_m; });
      s.inflection_points = spread(found, [](const HeuristicRow& r) { return r.inflection_points; });
      out.push_back(s);
    }
  }
  return out;
}

std::vector<AblationSummary> ablation_summaries(const ExperimentResults& res) {
  std::vector<AblationSummary> out;
  for (const ExperimentMap& m : res.maps) {
    for (const AblationVariant& v : ablation_variants()) {
      AblationSummary s;
      s.map = m.name;
      s.variant = v.id;
      std::vector<const AblationRow*> found;
      for (const AblationRow& r : res.ablation) {
        if (r.map != m.name || r.variant != v.id) continue;
        if (r.pair < 0) {
          s.showcase = r;
          continue;
        }
        ++s.pairs;
        if (!r.found) continue;
        found.push_back(&r);
        s.corner_crossings += r.corner_crossings;
        s.routes_crossing += r.corner_crossings > 0;
      }
      s.found = static_cast<int>(found.size());
      s.time_ms = spread(found, [](const AblationRow& r) { return r.time_ms; });
      s.length_m = spread(found, [](const AblationRow& r) { return r.length_m; });
      s.inflection_points = spread(found, [](const AblationRow& r) { return r.inflection_points; });
      s.sharp_turns = spread(found, [](const AblationRow& r) { return r.sharp_turns; });
      s.max_curvature = spread(found, [](const AblationRow& r) { return r.max_curvature; });
      s.min_clearance_m = spread(found, [](const AblationRow& r) { return r.min_clearance_m; });
      s.mean_clearance_m = spread(found, [](const AblationRow& r) { return r.mean_clearance_m; });
      s.mean_centre_offset_m = spread(found, [](const AblationRow& r) { return r.mean_centre_offset_m; });
      out.push_back(s);
    }
  }
  return out;
}

std::vector<SmoothingSummary> smoothing_summaries(const ExperimentResults& res) {
  std::vector<SmoothingSummary> out;
  for (const ExperimentMap& m : res.maps) {
    SmoothingSummary s;
    s.map = m.name;
    std::vector<const SmoothingRow*> rows;
    for (const SmoothingRow& r : res.smoothing) {
      if (r.map != m.name) continue;
      rows.push_back(&r);
      if (r.degree >= 3 && r.degree <= 5) ++s.degree_count[r.degree - 3];
      s.unchanged += r.branch == "unchanged";
      s.accepted += r.branch == "accepted";
      s.reduced_s += r.branch == "reduced_s";
      s.repaired += r.branch == "repaired";
      s.fell_back += r.branch == "fell_back";
      s.collisions_avoided += r.collisions_avoided;
      s.routes_repaired += r.collisions_avoided > 0;
    }
    s.routes = static_cast<int>(rows.size());
    s.s = spread(rows, [](const SmoothingRow& r) { return r.s; });
    s.initial_s = spread(rows, [](const SmoothingRow& r) { return r.initial_s; });
    s.score = spread(rows, [](const SmoothingRow& r) { return r.score; });
    s.max_deviation_m = spread(rows, [](const SmoothingRow& r) { return r.max_deviation_m; });
    s.d_max_m = spread(rows, [](const SmoothingRow& r) { return r.d_max_m; });
    s.deviation_ratio =
        spread(rows, [](const SmoothingRow& r) { return r.d_max_m > 0 ? r.max_deviation_m / r.d_max_m : 0.0; });
    s.fits = spread(rows, [](const SmoothingRow& r) { return r.fits; });
    s.time_ms = spread(rows, [](const SmoothingRow& r) { return r.time_ms; });
    s.raw_max_curvature = spread(rows, [](const SmoothingRow& r) { return r.raw_max_curvature; });
    s.smoothed_max_curvature = spread(rows, [](const SmoothingRow& r) { return r.smoothed_max_curvature; });
    s.raw_mean_curvature = spread(rows, [](const SmoothingRow& r) { return r.raw_mean_curvature; });
    s.smoothed_mean_curvature = spread(rows, [](const SmoothingRow& r) { return r.smoothed_mean_curvature; });
    s.raw_sharp_turns = spread(rows, [](const SmoothingRow& r) { return r.raw_sharp_turns; });
    s.smoothed_sharp_turns = spread(rows, [](const SmoothingRow& r) { return r.smoothed_sharp_turns; });
    out.push_back(s);
  }
  return out;
}

std::vector<DwaSummary> dwa_summaries(const ExperimentResults& res) {
  std::vector<DwaSummary> out;
  for (const ExperimentMap& m : res.maps) {
    // In the order of the tables: non-reactive agents (rectangle, disc, the oracle), then yielding ones.
    struct Key {
      const char *agents, *footprint, *controller;
    };
    std::vector<Key> keys;
    for (const char* fp : {"rectangle", "disc"})
      for (const char* c : {"classic", "improved_frozen", "improved"}) keys.push_back({"non_reactive", fp, c});
    keys.push_back({"non_reactive", "rectangle", "improved_oracle"});
    for (const char* c : {"classic", "improved_frozen", "improved"}) keys.push_back({"yielding", "rectangle", c});
    for (const Key& k : keys) {
      DwaSummary s;
      s.map = m.name;
      s.controller = k.controller;
      s.footprint = k.footprint;
      s.agents = k.agents;
      s.min_gap_m = 1e9;
      std::vector<const DwaRow*> rows, reached;
      for (const DwaRow& r : res.dwa) {
        if (r.map != m.name || r.controller != k.controller || r.footprint != k.footprint || r.agents != k.agents) continue;
        if (r.status == "not_run") {
          ++s.start_blocked;
          continue;
        }
        rows.push_back(&r);
        ++s.runs;
        if (r.status == "reached") reached.push_back(&r);
        s.reached += r.status == "reached";
        s.collided += r.status == "collided";
        s.collided_map += r.status == "collided" && r.collided_with == "map";
        s.collided_static += r.status == "collided" && r.collided_with == "static";
        s.collided_moving += r.status == "collided" && r.collided_with == "moving";
        s.blocked += r.status == "blocked";
        s.blocked_unmoved += r.status == "blocked" && r.distance_m < 0.1;
        s.timeout += r.status == "timeout";
        s.at_fault += r.at_fault;
        s.hit_standing += r.survivability_s < SimulationParams{}.max_time - 1e-9;
        s.not_at_fault += r.not_at_fault;
        s.min_gap_m = std::min(s.min_gap_m, r.min_obstacle_distance_m);
      }
      if (rows.empty()) s.min_gap_m = 0.0;
      s.time_to_goal_s = spread(reached, [](const DwaRow& r) { return r.time_to_goal_s; });
      s.mean_deviation_m = spread(rows, [](const DwaRow& r) { return r.mean_deviation_m; });
      s.max_deviation_m = spread(rows, [](const DwaRow& r) { return r.max_deviation_m; });
      s.w_std = spread(rows, [](const DwaRow& r) { return r.w_std; });
      s.w_variation = spread(rows, [](const DwaRow& r) { return r.w_variation; });
      s.barn_score = spread(rows, [](const DwaRow& r) { return r.barn_score; });
      s.survivability_s = spread(rows, [](const DwaRow& r) { return r.survivability_s; });
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace

std::string ClaimCheck::verdict() const {
  if (maps == 0) return "not measured";
  if (maps_holding == maps) return "holds";
  if (maps_holding == 0) return "does not hold";
  return "holds on " + std::to_string(maps_holding) + " of " + std::to_string(maps) + " maps";
}

ReportSummary summarise(const ExperimentResults& res) {
  ReportSummary s;
  s.heuristics = heuristic_summaries(res);
  s.ablation = ablation_summaries(res);
  s.smoothing = smoothing_summaries(res);
  s.dwa = dwa_summaries(res);
  s.claims = check_paper_claims(res, s);
  return s;
}

}  // namespace drift::experiments
