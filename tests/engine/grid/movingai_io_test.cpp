#include "engine/grid/movingai_io.hpp"

#include <gtest/gtest.h>

#include "engine/core/engine_error.hpp"

namespace drift {
namespace {

const std::string kData = std::string(DRIFT_SHARED_DATA_DIR) + "/movingai/";

TEST(MovingAiIo, ReadsTerrainWithoutFlipping) {
  const OccupancyGrid g = parse_movingai_map("type octile\nheight 2\nwidth 4\nmap\n.@GT\nSOW.\n");
  EXPECT_EQ(g.width(), 4);
  EXPECT_EQ(g.height(), 2);
  EXPECT_TRUE(g.is_free({0, 0}));
  EXPECT_FALSE(g.is_free({1, 0}));
  EXPECT_TRUE(g.is_free({2, 0}));
  EXPECT_FALSE(g.is_free({3, 0}));
  EXPECT_TRUE(g.is_free({0, 1}));
  EXPECT_FALSE(g.is_free({1, 1}));
  EXPECT_FALSE(g.is_free({2, 1}));
  EXPECT_TRUE(g.is_free({3, 1}));
}

TEST(MovingAiIo, ReadsTheBenchmarkFiles) {
  const OccupancyGrid g = read_movingai_map(kData + "arena.map");
  EXPECT_EQ(g.width(), 49);
  EXPECT_EQ(g.height(), 49);
  const auto s = read_movingai_scenarios(kData + "arena.map.scen");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s[0].start, (Cell{1, 11}));
  EXPECT_EQ(s[0].goal, (Cell{1, 12}));
  EXPECT_DOUBLE_EQ(s[0].optimal_length, 1.0);
  EXPECT_DOUBLE_EQ(s[2].optimal_length, 3.41421);
  EXPECT_NEAR(s[2].printed_precision, 0.5e-5, 1e-12);
}

void expect_bad_map(const std::string& text, const std::string& needle) {
  try {
    parse_movingai_map(text);
    FAIL() << "expected an error";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidFormat);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(MovingAiIo, MalformedMapsNameTheProblem) {
  expect_bad_map("", "type octile");
  expect_bad_map("type octile\nheight x\nwidth 2\nmap\n", "height");
  expect_bad_map("type octile\nheight 0\nwidth 2\nmap\n", "between");
  expect_bad_map("type octile\nheight 2\nwidth 2\nmop\n..\n..\n", "'map'");
  expect_bad_map("type octile\nheight 2\nwidth 2\nmap\n..\n", "has 1 rows");
  expect_bad_map("type octile\nheight 2\nwidth 3\nmap\n..\n...\n", "row 0 has 2");
  expect_bad_map("type octile\nheight 1\nwidth 2\nmap\n.x\n", "unknown terrain");
}

TEST(MovingAiIo, OversizeMapIsRefusedBeforeAllocation) {
  try {
    parse_movingai_map("type octile\nheight 100000\nwidth 100000\nmap\n", 1'000'000);
    FAIL();
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  }
}

TEST(MovingAiIo, MalformedScenarios) {
  EXPECT_THROW(parse_movingai_scenarios("version 1\n0\tm.map\t4\t4\t1\t1\t2\n"), EngineError);
  EXPECT_THROW(parse_movingai_scenarios("0\tm.map\t4\t4\t1\t1\t2\t2\t1\n"), EngineError);
  EXPECT_THROW(parse_movingai_scenarios("version 1\n0\tm.map\t4\t4\t1\t1\t2\t2\tabc\n"), EngineError);
  EXPECT_THROW(parse_movingai_scenarios("version 1\n0\tm.map\t4\t4\t1\t1\t2\t2\t-1\n"), EngineError);
  EXPECT_EQ(parse_movingai_scenarios("version 1\n").size(), 0u);
}

}  // namespace
}  // namespace drift
