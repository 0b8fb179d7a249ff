#pragma once
// The report's tables: means and spreads of the rows per map and variant, and the paper's
// claims checked against them.
#include <string>
#include <vector>

#include "experiments/experiment_types.hpp"

namespace drift::experiments {

struct Spread {
  int n = 0;
  double mean = 0.0, sd = 0.0, min = 0.0, median = 0.0, max = 0.0;
};
Spread spread_of(std::vector<double> values);

struct HeuristicSummary {
  std::string map, heuristic;
  int pairs = 0, found = 0;
  Spread time_ms, search_nodes, extended_nodes, length_m, inflection_points;
  HeuristicRow showcase;
};

struct AblationSummary {
  std::string map, variant;
  int pairs = 0, found = 0;
  Spread time_ms, length_m, inflection_points, sharp_turns, max_curvature, min_clearance_m, mean_clearance_m,
      mean_centre_offset_m;
  long corner_crossings = 0;  // summed over the pairs
  int routes_crossing = 0;    // pairs with at least one
  AblationRow showcase;
};

struct SmoothingSummary {
  std::string map;
  int routes = 0;
  int degree_count[3] = {0, 0, 0};  // k = 3, 4, 5
  int unchanged = 0, accepted = 0, reduced_s = 0, repaired = 0, fell_back = 0;
  Spread s, initial_s, score, max_deviation_m, d_max_m, deviation_ratio, fits, time_ms;
  Spread raw_max_curvature, smoothed_max_curvature, raw_mean_curvature, smoothed_mean_curvature;
  Spread raw_sharp_turns, smoothed_sharp_turns;
  long collisions_avoided = 0;
  int routes_repaired = 0;  // with at least one rejected curve
};

struct DwaSummary {
  std::string map, controller, footprint, agents;
  int runs = 0, reached = 0, collided = 0, collided_map = 0, collided_static = 0, collided_moving = 0, blocked = 0,
      timeout = 0;
  int blocked_unmoved = 0;  // ended blocked without having moved 10 cm
  int start_blocked = 0;    // the footprint did not fit at the start or goal: not run
  int at_fault = 0, not_at_fault = 0;  // contacts with movers over the runs
  Spread time_to_goal_s, mean_deviation_m, max_deviation_m, w_std, w_variation;
  Spread barn_score;                   // over every run (0 for those that did not reach)
  Spread survivability_s;              // of the scenarios run
  int hit_standing = 0;                // scenarios where a standing robot is touched within the run's time
  double min_gap_m = 0.0;
};

struct ClaimCheck {
  std::string claim;     // the paper's words
  std::string measured;  // our figures, per map
  int maps_holding = 0, maps = 0;
  std::string verdict() const;  // holds / holds on k of n maps / does not hold
};

struct ReportSummary {
  std::vector<HeuristicSummary> heuristics;
  std::vector<AblationSummary> ablation;
  std::vector<SmoothingSummary> smoothing;
  std::vector<DwaSummary> dwa;
  std::vector<ClaimCheck> claims;
};

ReportSummary summarise(const ExperimentResults& results);

}  // namespace drift::experiments
