#pragma once
// The rows of one start/goal pair for the route experiments: Table 1 (the four heuristics,
// classic A*), the ablation (classic A* with the paper's improvements added in turn) and
// the smoothing of Drift's improved route.
#include <vector>

#include "experiments/experiment_types.hpp"
#include "engine/nav/route_planner.hpp"

namespace drift::experiments {

struct AblationVariant {
  const char* id;
  const char* label;
  bool corner_rule;
  WidthTerm width_term;
  bool smoothing;
};

// classic, +corner rule, +width term in h, +smoothing (the paper's method), and the same
// with the width term in g (Drift's default); octile heuristic throughout.
const std::vector<AblationVariant>& ablation_variants();
const char* const kImprovedVariant = "corner+g+smooth";  // Drift's default route
const char* const kPaperVariant = "corner+h+smooth";     // the paper's form

// The search parameters of Table 1 (classic A*) and of a variant.
SearchParams classic_search(Heuristic h);
RouteOptions variant_options(const AblationVariant& v);

struct PairRows {
  std::vector<HeuristicRow> heuristics;
  std::vector<AblationRow> ablation;
  SmoothingRow smoothing;
  bool has_smoothing = false;
  std::vector<NamedPath> heuristic_paths, ablation_paths;  // metric paths, when keep_paths
};

PairRows route_rows(RoutePlanner& planner, const std::string& map, int pair, Cell start, Cell goal,
                    bool keep_paths);

}  // namespace drift::experiments
