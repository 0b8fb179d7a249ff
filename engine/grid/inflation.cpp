#include "engine/grid/inflation.hpp"

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {

OccupancyGrid inflate(const OccupancyGrid& grid, const DistanceField& clearance, double radius) {
  if (!std::isfinite(radius) || radius < 0.0) {
    throw EngineError(ErrorCode::InvalidArgument, "robot radius must be a finite number >= 0 [m]");
  }
  OccupancyGrid out = grid;
  const float needed = static_cast<float>(radius + std::sqrt(0.5) * grid.resolution());
  auto& cells = out.cells();
  const auto& dist = clearance.values();
  for (std::size_t k = 0; k < cells.size(); ++k) {
    cells[k] = (cells[k] == CellState::Free && dist[k] >= needed) ? CellState::Free
                                                                  : CellState::Occupied;
  }
  return out;
}

}  // namespace drift
