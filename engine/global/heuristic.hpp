#pragma once
// The four distance heuristics of paper 2.3, in cells; the search scales them by the resolution.
#include <optional>
#include <string>

namespace drift {

enum class Heuristic { Euclidean, Manhattan, Chebyshev, Octile };

// dx, dy are absolute cell differences.
double heuristic_cells(Heuristic h, double dx, double dy);

const char* to_string(Heuristic h);
// "euclidean", "manhattan", "chebyshev", "octile" (also "diagonal"); nullopt for others.
std::optional<Heuristic> heuristic_from_string(const std::string& name);

}  // namespace drift
