#include "engine/global/heuristic.hpp"

#include <algorithm>
#include <cmath>

namespace drift {

double heuristic_cells(Heuristic h, double dx, double dy) {
  switch (h) {
    case Heuristic::Euclidean: return std::sqrt(dx * dx + dy * dy);
    case Heuristic::Manhattan: return dx + dy;
    case Heuristic::Chebyshev: return std::max(dx, dy);
    case Heuristic::Octile: return dx + dy + (std::sqrt(2.0) - 2.0) * std::min(dx, dy);
  }
  return 0.0;
}

const char* to_string(Heuristic h) {
  switch (h) {
    case Heuristic::Euclidean: return "euclidean";
    case Heuristic::Manhattan: return "manhattan";
    case Heuristic::Chebyshev: return "chebyshev";
    case Heuristic::Octile: return "octile";
  }
  return "octile";
}

std::optional<Heuristic> heuristic_from_string(const std::string& name) {
  if (name == "euclidean") return Heuristic::Euclidean;
  if (name == "manhattan") return Heuristic::Manhattan;
  if (name == "chebyshev") return Heuristic::Chebyshev;
  if (name == "octile" || name == "diagonal") return Heuristic::Octile;
  return std::nullopt;
}

}  // namespace drift
