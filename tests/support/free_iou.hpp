#pragma once
// Intersection over union of free space between a truth grid and an imported one, compared
// at the truth's cell centres in world coordinates (the import's grid has its own origin
// and may have its own resolution), plus the import's free cells outside the truth grid.
#include "engine/grid/occupancy_grid.hpp"

namespace drift::test {

struct FreeOverlap {
  long long both = 0, truth_only = 0, imported_only = 0;
  double iou() const { return both + truth_only + imported_only ? static_cast<double>(both) / (both + truth_only + imported_only) : 0.0; }
};

// Counted in truth cells; an imported cell finer than the truth's is sampled at truth centres.
FreeOverlap free_overlap(const OccupancyGrid& truth, const OccupancyGrid& imported);
// The same, printed as a [ numbers ] line for the test log, returning the IoU.
double free_iou(const OccupancyGrid& truth, const OccupancyGrid& imported);

}  // namespace drift::test
