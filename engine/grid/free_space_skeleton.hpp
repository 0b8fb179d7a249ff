#pragma once
// The skeleton of a grid's free space: Zhang and Suen's thinning ("A fast parallel algorithm
// for thinning digital patterns", CACM 1984), the same rule as OpenCV's
// cv::ximgproc::thinning(THINNING_ZHANGSUEN), which a test holds it to. Each pass visits
// only the pixels next to what the last pass removed instead of the whole image, so the
// work grows with the free area, not the map's (32x faster on mine_b: bench/graph_bench.cpp).
#include <cstdint>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"

namespace drift {

// Row-major over the grid, 1 on the skeleton and 0 elsewhere. Free cells are the pattern;
// occupied and unknown cells are background. Cells on the grid's outer ring are never
// removed (as in OpenCV's), and a closed map has none there.
std::vector<std::uint8_t> free_space_skeleton(const OccupancyGrid& grid);

}  // namespace drift
