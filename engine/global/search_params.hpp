#pragma once
// Parameters of one A* search, with their defaults and units.
#include <cstdint>
#include <optional>
#include <string>

#include "engine/global/heuristic.hpp"

namespace drift {

// Where the roadway width penalty P(n) of paper 2.3 enters the search.
enum class WidthTerm {
  Off,          // classic A*
  InHeuristic,  // paper 2.3: h(n) = D(n, goal) + lambda * P(n) * 1 m
  InCost,       // consistent variant: an edge a->b costs |ab| * (1 + lambda * (P(a) + P(b)) / 2)
};

const char* to_string(WidthTerm t);
std::optional<WidthTerm> width_term_from_string(const std::string& name);  // "off", "h", "g"

struct SearchParams {
  Heuristic heuristic = Heuristic::Octile;
  bool corner_rule = true;             // paper 2.2: no diagonal past a blocked orthogonal cell
  WidthTerm width_term = WidthTerm::Off;
  double lambda = 0.0;                 // weight of the width penalty [-]; 0 = classic
  std::int64_t max_expansions = 0;     // stop with LimitReached after this many; 0 = no limit
  double max_time_ms = 0.0;            // stop with LimitReached after this long [ms]; 0 = none
  int batch_size = 2048;               // cells per observer batch
  // f = g + w h (weighted A*): a route costs at most w times the best, found with far fewer
  // cells expanded where the heuristic falls short of the cost everywhere by about the same
  // (a landmark beside the goal); 1 = optimal.
  double heuristic_weight = 1.0;

  // Throws EngineError(InvalidArgument) naming the bad field.
  void validate() const;
};

// The improved A* as Drift runs it by default: the corner rule and the width penalty as an
// edge cost in g (it centres paths better than the penalty in h at a small length cost; a
// test on the bundled maps measures both), with an admissible heuristic.
inline constexpr double kDefaultWidthLambda = 2.0;
inline SearchParams improved_search_params() {
  SearchParams p;
  p.corner_rule = true;
  p.width_term = WidthTerm::InCost;
  p.lambda = kDefaultWidthLambda;
  return p;
}

}  // namespace drift
