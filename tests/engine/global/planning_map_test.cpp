// A planning map built from a base map and more blocked cells (what a replan does) equals,
// field by field and bit for bit, the map built from scratch on the same grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>

#include "engine/global/planning_map.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/local/obstacles.hpp"
#include "tests/support/bundled_files.hpp"

namespace drift {
namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <class T>
std::size_t first_difference(const std::vector<T>& a, const std::vector<T>& b) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::memcmp(&a[k], &b[k], sizeof(T)) != 0) return k;
  }
  return a.size();
}

void expect_same_fields(const PlanningMap& incremental, const PlanningMap& scratch, const std::string& what) {
  const auto& a = incremental, &b = scratch;
  EXPECT_TRUE(same_bits(a.grid().cells().dense(), b.grid().cells().dense())) << what;
  const std::vector<float> ca = a.clearance().values().dense(), cb = b.clearance().values().dense();
  EXPECT_TRUE(same_bits(ca, cb)) << what << ": clearance first differs at " << first_difference(ca, cb);
  // W and o, as the chords they are read from.
  const std::vector<std::uint32_t> wa = a.roadway_width().chords().dense(), wb = b.roadway_width().chords().dense();
  EXPECT_TRUE(same_bits(wa, wb)) << what << ": W and o first differ at " << first_difference(wa, wb);
  const std::vector<std::uint8_t> ha = a.headings().dense(), hb = b.headings().dense();
  EXPECT_TRUE(same_bits(ha, hb)) << what << ": heading masks first differ at " << first_difference(ha, hb);
  EXPECT_TRUE(same_bits(a.traversable().cells().dense(), b.traversable().cells().dense())) << what;
  const std::vector<std::uint16_t> pa = a.penalty().dense(), pb = b.penalty().dense();
  EXPECT_TRUE(same_bits(pa, pb)) << what << ": penalty first differs at " << first_difference(pa, pb);
}

// Obstacles of the kinds a simulation burns in: fallen ore (discs and polygons) on free
// cells, a walker's disc, some against a wall or the map's edge.
std::vector<StaticObstacle> random_obstacles(const PlanningMap& map, std::mt19937_64& rng, int count) {
  const OccupancyGrid& g = map.grid();
  std::uniform_int_distribution<int> x(0, g.width() - 1), y(0, g.height() - 1);
  std::uniform_real_distribution<double> size(0.2, 1.5), unit(-1.0, 1.0);
  std::vector<StaticObstacle> out;
  while (static_cast<int>(out.size()) < count) {
    const Cell c{x(rng), y(rng)};
    if (!g.is_free(c)) continue;
    StaticObstacle o;
    o.centre = g.centre_of(c);
    o.radius = size(rng);
    if (out.size() % 3 == 2) {
      o.is_polygon = true;
      for (int i = 0; i < 4; ++i) o.polygon.push_back({o.centre.x + size(rng) * unit(rng), o.centre.y + size(rng) * unit(rng)});
    }
    out.push_back(o);
  }
  return out;
}

class PlanningMapUpdate : public ::testing::TestWithParam<const char*> {};

TEST_P(PlanningMapUpdate, EqualsTheMapBuiltFromScratch) {
  RobotParams robot;
  const PlanningMap base(read_ros_map(test::bundled_map_file(std::string(GetParam()) + ".yaml")),
                         PlanningMapParams::for_robot(robot));
  std::mt19937_64 rng(7);
  for (int round = 0; round < 6; ++round) {
    OccupancyGrid grid = base.grid();
    std::size_t blocked = 0;
    for (const StaticObstacle& o : random_obstacles(base, rng, 1 + round * 2)) blocked += burn_into(grid, o).size();
    ASSERT_GT(blocked, 0u);
    const PlanningMap scratch(grid, base.params());
    const PlanningMap incremental(base, std::move(grid));
    expect_same_fields(incremental, scratch, std::string(GetParam()) + " round " + std::to_string(round));
  }
  // The updates shared the base's tiles and copied those they changed: the base is as built.
  expect_same_fields(base, PlanningMap(base.grid(), base.params()), std::string(GetParam()) + " base after the updates");
}

TEST(PlanningMapTiles, EachFieldStoresOnlyTheTilesHoldingFreeCells) {
  const PlanningMap map(read_ros_map(test::bundled_map_file("mine_b.yaml")), {});
  const OccupancyGrid& g = map.grid();
  constexpr int side = TiledField<float>::kSide;
  std::size_t holding_free = 0, mixed = 0, tiles = 0;
  for (int ty = 0; ty < g.height(); ty += side) {
    for (int tx = 0; tx < g.width(); tx += side) {
      bool any = false, all = true;
      for (int y = ty; y < std::min(g.height(), ty + side); ++y) {
        for (int x = tx; x < std::min(g.width(), tx + side); ++x) {
          any = any || g.at({x, y}) == CellState::Free;
          all = all && g.at({x, y}) == CellState::Free;
        }
      }
      holding_free += any;
      mixed += any && !all;
      ++tiles;
    }
  }
  ASSERT_LT(holding_free, tiles);
  // The grid itself stores the tiles of roadway edge (all rock and all roadway are one value
  // each); the traversable grid no more than the tiles holding free cells.
  EXPECT_EQ(g.cells().stored_tiles(), mixed);
  EXPECT_LE(map.traversable().cells().stored_tiles(), holding_free);
  EXPECT_GT(map.traversable().cells().stored_tiles(), 0u);
  EXPECT_EQ(map.clearance().values().stored_tiles(), holding_free);
  EXPECT_EQ(map.roadway_width().chords().stored_tiles(), holding_free);
  // A tile whose free cells all have P_max, the fill (a narrow spot), or no heading needs none.
  EXPECT_LE(map.penalty().stored_tiles(), holding_free);
  EXPECT_GT(map.penalty().stored_tiles(), holding_free * 9 / 10);
  EXPECT_LE(map.headings().stored_tiles(), holding_free);
  EXPECT_GT(map.headings().stored_tiles(), 0u);
  std::printf("mine_b: %zu of %zu tiles hold free cells\n", holding_free, tiles);
}

INSTANTIATE_TEST_SUITE_P(BundledMaps, PlanningMapUpdate, ::testing::Values("demo", "mine_a"));

TEST(PlanningMapUpdateEdges, ACellFreedAgainIsBuiltFromScratchAndNothingChangedIsTheBase) {
  RobotParams robot;
  const PlanningMap base(read_ros_map(test::kDemoYaml), PlanningMapParams::for_robot(robot));
  // An unchanged grid: the base's fields.
  const PlanningMap same(base, base.grid());
  expect_same_fields(same, base, "unchanged");
  // One occupied cell made free: not a blocking, so the fields are built again in full.
  OccupancyGrid grid = base.grid();
  const std::vector<CellState> cells = grid.cells().dense();
  for (std::int64_t k = 0; k < grid.cell_count(); ++k) {
    if (cells[static_cast<std::size_t>(k)] == CellState::Occupied) {
      grid.set(grid.cell_of_index(k), CellState::Free);
      break;
    }
  }
  StaticObstacle o;
  o.centre = base.grid().centre_of({base.grid().width() / 2, base.grid().height() / 2});
  o.radius = 0.8;
  burn_into(grid, o);
  const PlanningMap scratch(grid, base.params());
  expect_same_fields(PlanningMap(base, grid), scratch, "freed");
  // Blocked cells on the map's edge and a whole row across it.
  OccupancyGrid edge = base.grid();
  for (int x = 0; x < edge.width(); ++x) edge.set({x, edge.height() / 2}, CellState::Occupied);
  edge.set({0, 0}, CellState::Occupied);
  edge.set({edge.width() - 1, edge.height() - 1}, CellState::Unknown);
  expect_same_fields(PlanningMap(base, edge), PlanningMap(edge, base.params()), "edge");
}

}  // namespace
}  // namespace drift
