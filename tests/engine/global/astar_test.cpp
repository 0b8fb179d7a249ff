#include "engine/global/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/global/width_penalty.hpp"
#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

const double kSqrt2 = std::sqrt(2.0);

SearchResult plan(const test::AsciiMap& m, SearchParams p = {}) {
  AStar a(m.grid);
  return a.search(m.start, m.goal, p);
}

TEST(AStar, StraightLine) {
  const auto m = test::parse_ascii_map({"S....G"});
  const auto r = plan(m);
  ASSERT_EQ(r.status, SearchStatus::Found);
  EXPECT_DOUBLE_EQ(r.length_m, 5.0);
  EXPECT_EQ(r.path.size(), 6u);
  EXPECT_EQ(r.path.front(), m.start);
  EXPECT_EQ(r.path.back(), m.goal);
}

TEST(AStar, StartEqualsGoal) {
  const OccupancyGrid g(3, 3, 1.0);
  AStar a(g);
  const auto r = a.search({1, 1}, {1, 1}, {});
  ASSERT_EQ(r.status, SearchStatus::Found);
  EXPECT_EQ(r.path.size(), 1u);
  EXPECT_EQ(r.length_m, 0.0);
}

TEST(AStar, OneByOneMap) {
  const OccupancyGrid g(1, 1, 0.1);
  AStar a(g);
  EXPECT_EQ(a.search({0, 0}, {0, 0}, {}).status, SearchStatus::Found);
  EXPECT_EQ(a.search({0, 0}, {1, 0}, {}).status, SearchStatus::GoalOutsideMap);
}

TEST(AStar, StartOrGoalOutsideTheMap) {
  const OccupancyGrid g(4, 4, 1.0);
  AStar a(g);
  EXPECT_EQ(a.search({-1, 0}, {1, 1}, {}).status, SearchStatus::StartOutsideMap);
  EXPECT_EQ(a.search({1, 1}, {4, 0}, {}).status, SearchStatus::GoalOutsideMap);
}

TEST(AStar, StartBlockedAndGoalBlocked) {
  const auto m = test::parse_ascii_map({"#..#"});
  AStar a(m.grid);
  EXPECT_EQ(a.search({0, 0}, {2, 0}, {}).status, SearchStatus::StartBlocked);
  EXPECT_EQ(a.search({1, 0}, {3, 0}, {}).status, SearchStatus::GoalBlocked);
}

TEST(AStar, MapOfAllObstacles) {
  const OccupancyGrid g(5, 5, 1.0, {}, CellState::Occupied);
  AStar a(g);
  EXPECT_EQ(a.search({0, 0}, {4, 4}, {}).status, SearchStatus::StartBlocked);
}

TEST(AStar, GoalUnreachable) {
  const auto m = test::parse_ascii_map({
      "S.#..",
      "..#.G",
      "..#..",
  });
  const auto r = plan(m);
  EXPECT_EQ(r.status, SearchStatus::NoPath);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.counters.closed, 6);  // every reachable cell was expanded once
}

TEST(AStar, UnknownCellsAreBlocked) {
  const auto m = test::parse_ascii_map({"S?G"});
  EXPECT_EQ(plan(m).status, SearchStatus::NoPath);
}

TEST(AStar, CornerRuleForbidsCuttingAnObstacleCorner) {
  // Classic A* goes diagonally past the corner of the wall; the corner rule goes round it.
  const auto m = test::parse_ascii_map({
      "...G",
      ".#..",
      "S#..",
  });
  SearchParams classic;
  classic.corner_rule = false;
  const auto cut = plan(m, classic);
  const auto safe = plan(m);
  ASSERT_EQ(cut.status, SearchStatus::Found);
  ASSERT_EQ(safe.status, SearchStatus::Found);
  EXPECT_DOUBLE_EQ(cut.length_m, 3.0 + kSqrt2);  // (0,1) -> (1,2) slips past the wall's corner
  EXPECT_DOUBLE_EQ(safe.length_m, 5.0);          // up the left column, then along the top
  for (std::size_t i = 1; i < safe.path.size(); ++i) {
    const Cell a = safe.path[i - 1], b = safe.path[i];
    if (a.x != b.x && a.y != b.y) {
      EXPECT_TRUE(m.grid.is_free({b.x, a.y}) && m.grid.is_free({a.x, b.y}));
    }
  }
}

TEST(AStar, DiagonalSqueezeBetweenTwoObstacles) {
  // Two blocks touching at a corner: only corner cutting slips through.
  const auto m = test::parse_ascii_map({
      "#G",
      "S#",
  });
  SearchParams classic;
  classic.corner_rule = false;
  EXPECT_EQ(plan(m, classic).status, SearchStatus::Found);
  EXPECT_EQ(plan(m).status, SearchStatus::NoPath);
}

TEST(AStar, AdmissibleHeuristicsGiveTheSameOptimalCost) {
  const auto m = test::parse_ascii_map({
      "S.......#.......",
      "..####..#..###..",
      ".....#..#....#..",
      ".###.#.....#.#..",
      "...#.####..#...G",
  });
  const double optimal = plan(m).length_m;
  for (Heuristic h : {Heuristic::Euclidean, Heuristic::Chebyshev}) {
    SearchParams p;
    p.heuristic = h;
    EXPECT_DOUBLE_EQ(plan(m, p).length_m, optimal) << to_string(h);
  }
  SearchParams manhattan;
  manhattan.heuristic = Heuristic::Manhattan;  // inadmissible on 8 neighbours: a path, maybe longer
  const auto r = plan(m, manhattan);
  ASSERT_EQ(r.status, SearchStatus::Found);
  EXPECT_GE(r.length_m, optimal - 1e-12);
}

class RecordingObserver : public SearchObserver {
 public:
  void on_batch(std::span<const Cell> opened, std::span<const Cell> closed) override {
    ++batches;
    opened_total += static_cast<std::int64_t>(opened.size());
    closed_total += static_cast<std::int64_t>(closed.size());
    for (Cell c : closed) last_closed = c;
  }
  int batches = 0;
  std::int64_t opened_total = 0;
  std::int64_t closed_total = 0;
  Cell last_closed{-1, -1};
};

TEST(AStar, ObserverBatchesAddUpToTheCounters) {
  const OccupancyGrid g(60, 40, 1.0);
  AStar a(g);
  SearchParams p;
  p.batch_size = 16;
  p.heuristic = Heuristic::Euclidean;
  RecordingObserver obs;
  const auto r = a.search({0, 0}, {59, 39}, p, &obs);
  ASSERT_EQ(r.status, SearchStatus::Found);
  EXPECT_EQ(obs.opened_total, r.counters.opened);
  EXPECT_EQ(obs.closed_total, r.counters.closed);
  EXPECT_GT(obs.batches, 1);
  EXPECT_EQ(obs.last_closed, (Cell{59, 39}));
}

TEST(AStar, CancelledBeforeStartDoesNoWork) {
  const OccupancyGrid g(30, 30, 1.0);
  AStar a(g);
  CancelToken cancel;
  cancel.cancel();
  const auto r = a.search({0, 0}, {29, 29}, {}, nullptr, &cancel);
  EXPECT_EQ(r.status, SearchStatus::Cancelled);
  EXPECT_EQ(r.counters.closed, 0);
}

// Cancels the search from inside, the way a server thread would from outside.
class CancellingObserver : public SearchObserver {
 public:
  explicit CancellingObserver(CancelToken& t) : token_(t) {}
  void on_batch(std::span<const Cell>, std::span<const Cell>) override { token_.cancel(); }

 private:
  CancelToken& token_;
};

TEST(AStar, CancelledMidSearchStopsWithAStatus) {
  const OccupancyGrid g(400, 400, 1.0);
  AStar a(g);
  CancelToken cancel;
  CancellingObserver obs(cancel);
  SearchParams p;
  p.heuristic = Heuristic::Chebyshev;  // a weak heuristic: the search would take long
  p.batch_size = 100;
  const auto r = a.search({0, 0}, {399, 399}, p, &obs, &cancel);
  EXPECT_EQ(r.status, SearchStatus::Cancelled);
  EXPECT_LE(r.counters.closed, 2048);
  EXPECT_TRUE(r.path.empty());
}

TEST(AStar, ExpansionLimitEndsTheSearch) {
  const OccupancyGrid g(100, 100, 1.0);
  AStar a(g);
  SearchParams p;
  p.max_expansions = 10;
  const auto r = a.search({0, 0}, {99, 99}, p);
  EXPECT_EQ(r.status, SearchStatus::LimitReached);
  EXPECT_EQ(r.counters.closed, 10);
}

TEST(AStar, ReusedAcrossSearchesGivesTheSameAnswers) {
  const auto m = test::parse_ascii_map({
      "S...#....",
      "..#.#.##.",
      "..#...#.G",
  });
  AStar a(m.grid);
  const auto first = a.search(m.start, m.goal, {});
  for (int i = 0; i < 5; ++i) a.search(m.goal, m.start, {});
  const auto again = a.search(m.start, m.goal, {});
  EXPECT_EQ(first.path, again.path);
  EXPECT_EQ(first.counters.closed, again.counters.closed);
}

TEST(AStar, InvalidParametersAreRejected) {
  const OccupancyGrid g(3, 3, 1.0);
  AStar a(g);
  SearchParams p;
  p.lambda = -1;
  EXPECT_THROW(a.search({0, 0}, {2, 2}, p), EngineError);
  p = {};
  p.lambda = std::nan("");
  EXPECT_THROW(a.search({0, 0}, {2, 2}, p), EngineError);
  p = {};
  p.width_term = WidthTerm::InCost;
  p.lambda = 1.0;  // this AStar has no penalty field
  EXPECT_THROW(a.search({0, 0}, {2, 2}, p), EngineError);
  p = {};
  p.max_time_ms = -5;
  EXPECT_THROW(a.search({0, 0}, {2, 2}, p), EngineError);
}

TEST(AStar, PenaltyInCostSteersAwayFromPenalisedCells) {
  // An open 3-row corridor: with the middle row cheap, the path keeps to it.
  const OccupancyGrid g(10, 3, 1.0);
  PenaltySteps penalty(10, 3, static_cast<std::uint16_t>(1.0f / kPenaltyStep));  // 1 everywhere
  for (int x = 0; x < 10; ++x) penalty.set({x, 1}, 0);
  AStar a(g, &penalty);
  SearchParams p;
  p.width_term = WidthTerm::InCost;
  p.lambda = 2.0;
  const auto r = a.search({0, 0}, {9, 0}, p);
  ASSERT_EQ(r.status, SearchStatus::Found);
  int middle = 0;
  for (Cell c : r.path) middle += c.y == 1;
  EXPECT_GE(middle, 6);
  EXPECT_GT(r.cost, r.length_m);
}

}  // namespace
}  // namespace drift
