#include "engine/grid/roadway_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <numeric>
#include <queue>

#include "engine/core/engine_error.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/grid/roadway_width.hpp"

namespace drift {
namespace {

OccupancyGrid generate(std::uint64_t seed, double w = 80.0, double h = 50.0) {
  RoadwayGeneratorParams p;
  p.extent_x_m = w;
  p.extent_y_m = h;
  p.seed = seed;
  return rasterize_layout(generate_roadway_layout(p), 0.1);
}

TEST(RoadwayGenerator, SameSeedSameMapOtherSeedOtherMap) {
  EXPECT_EQ(generate(7).cells().dense(), generate(7).cells().dense());
  EXPECT_NE(generate(7).cells().dense(), generate(8).cells().dense());
}

TEST(RoadwayGenerator, BundledMapsAreReproducedFromTheirSeeds) {
  // maps/README.md records how each bundled map was generated.
  EXPECT_EQ(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/demo.yaml").cells().dense(), generate(1, 80, 50).cells().dense());
}

TEST(RoadwayGenerator, ClosedAtTheBorderAndOneConnectedNetwork) {
  const OccupancyGrid g = generate(3, 160, 110);
  for (int x = 0; x < g.width(); ++x) {
    EXPECT_FALSE(g.is_free({x, 0}));
    EXPECT_FALSE(g.is_free({x, g.height() - 1}));
  }
  for (int y = 0; y < g.height(); ++y) {
    EXPECT_FALSE(g.is_free({0, y}));
    EXPECT_FALSE(g.is_free({g.width() - 1, y}));
  }
  // Flood fill from one free cell reaches every free cell.
  std::vector<char> seen(static_cast<std::size_t>(g.cell_count()), 0);
  std::queue<Cell> q;
  std::int64_t first = 0;
  while (g.at(g.cell_of_index(first)) != CellState::Free) ++first;
  q.push(g.cell_of_index(first));
  seen[first] = 1;
  std::int64_t reached = 0;
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop();
    ++reached;
    for (const Cell d : {Cell{1, 0}, Cell{-1, 0}, Cell{0, 1}, Cell{0, -1}}) {
      const Cell n{c.x + d.x, c.y + d.y};
      if (g.is_free(n) && !seen[g.index(n)]) {
        seen[g.index(n)] = 1;
        q.push(n);
      }
    }
  }
  EXPECT_EQ(reached, g.count(CellState::Free));
}

TEST(RoadwayGenerator, WidthsLookLikeMineRoadways) {
  const OccupancyGrid g = generate(4, 160, 110);
  const RoadwayWidth w(g);
  // Median cross-section width over free cells: about 4 m, between 3 and 6 m.
  std::vector<float> widths;
  for (std::int64_t k = 0; k < g.cell_count(); ++k) {
    if (g.at(g.cell_of_index(k)) == CellState::Free) widths.push_back(w.width_at(g.cell_of_index(k)));
  }
  std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
  const float median = widths[widths.size() / 2];
  EXPECT_GT(median, 3.3f);
  EXPECT_LT(median, 5.0f);
  const double free_fraction = static_cast<double>(widths.size()) / static_cast<double>(g.cell_count());
  EXPECT_GT(free_fraction, 0.1);
  EXPECT_LT(free_fraction, 0.4);
}

TEST(RoadwayGenerator, RejectsBadParameters) {
  RoadwayGeneratorParams p;
  p.extent_x_m = 5;
  EXPECT_THROW(generate_roadway_layout(p), EngineError);
  p = {};
  p.min_width_m = 7.0;
  EXPECT_THROW(generate_roadway_layout(p), EngineError);
  p = {};
  p.mean_width_m = std::nan("");
  EXPECT_THROW(generate_roadway_layout(p), EngineError);
}

}  // namespace
}  // namespace drift
