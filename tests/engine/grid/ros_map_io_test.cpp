#include "engine/grid/ros_map_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "tests/support/engine_error_check.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift {
namespace {

namespace fs = std::filesystem;
const std::string kRosMaps = std::string(DRIFT_SHARED_DATA_DIR) + "/rosmaps/";

// A scoped directory (tests/support/scoped_dir.hpp) that also writes text files.
struct TempDir : test::ScopedDir {
  TempDir() : ScopedDir("ros_map") {}
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
  }
};

// The ROS loader's semantics applied by hand to the bytes of the P5 test image (data README).
CellState ros_expected(unsigned char v) {
  const double occ = (255.0 - v) / 255.0;
  if (occ > 0.65) return CellState::Occupied;
  if (occ < 0.196) return CellState::Free;
  return CellState::Unknown;
}

TEST(RosMapIo, TestMapMatchesTheRosLoaderCellByCell) {
  const std::string pgm = read_file(kRosMaps + "testmap.pgm", 1 << 20);
  // "P5\n10 10\n255\n" then 100 bytes, image row 0 at the top.
  const std::string header = "P5\n10 10\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  const std::string pixels = pgm.substr(header.size());
  ASSERT_EQ(pixels.size(), 100u);

  const OccupancyGrid g = read_ros_map(kRosMaps + "testmap.yaml");  // names the PNG
  ASSERT_EQ(g.width(), 10);
  ASSERT_EQ(g.height(), 10);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(g.origin().x, 2.0);
  EXPECT_DOUBLE_EQ(g.origin().y, 3.0);
  EXPECT_DOUBLE_EQ(g.origin_yaw(), 1.0);
  for (int j = 0; j < 10; ++j) {
    for (int x = 0; x < 10; ++x) {
      EXPECT_EQ(g.at({x, 9 - j}), ros_expected(static_cast<unsigned char>(pixels[j * 10 + x])))
          << "image row " << j << " column " << x;
    }
  }
}

TEST(RosMapIo, PgmAndPngOfTheTestMapAgree) {
  TempDir dir;
  dir.write("pgm.yaml", "image: " + kRosMaps + "testmap.pgm\nresolution: 0.1\norigin: [2.0, 3.0, 1.0]\n");
  const OccupancyGrid a = read_ros_map(dir.file("pgm.yaml"));
  const OccupancyGrid b = read_ros_map(kRosMaps + "testmap.yaml");
  EXPECT_EQ(a.cells().dense(), b.cells().dense());
}

TEST(RosMapIo, TurtlebotWorldLoads) {
  const OccupancyGrid g = read_ros_map(kRosMaps + "turtlebot3_world.yaml");
  EXPECT_EQ(g.width(), 384);
  EXPECT_EQ(g.height(), 384);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(g.origin().x, -10.0);
  EXPECT_GT(g.count(CellState::Free), 0);
  EXPECT_GT(g.count(CellState::Occupied), 0);
  EXPECT_GT(g.count(CellState::Unknown), 0);
}

TEST(RosMapIo, WriteThenReadIsExact) {
  RoadwayGeneratorParams p;
  p.seed = 5;
  OccupancyGrid g = rasterize_layout(generate_roadway_layout(p), 0.1);
  // Sprinkle unknown cells so all three states go through the round trip.
  for (int x = 0; x < g.width(); x += 7) g.set({x, g.height() / 2}, CellState::Unknown);
  g.set_origin_yaw(0.25);
  TempDir dir;
  for (const std::string ext : {".pgm", ".png"}) {
    const std::string yaml = dir.file(ext == ".pgm" ? "with_pgm.yaml" : "with_png.yaml");
    write_ros_map(g, yaml, ext);
    const OccupancyGrid r = read_ros_map(yaml);
    EXPECT_EQ(r.width(), g.width());
    EXPECT_EQ(r.height(), g.height());
    EXPECT_EQ(r.resolution(), g.resolution());
    EXPECT_EQ(r.origin().x, g.origin().x);
    EXPECT_EQ(r.origin_yaw(), 0.25);
    EXPECT_EQ(r.cells().dense(), g.cells().dense()) << ext;
  }
  for (const auto& e : fs::directory_iterator(dir.file(""))) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "temporary file left behind";
  }
}

TEST(RosMapIo, NegateInvertsTheImage) {
  TempDir dir;
  dir.write("n.yaml", "image: " + kRosMaps + "testmap.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n");
  const OccupancyGrid n = read_ros_map(dir.file("n.yaml"));
  const OccupancyGrid p = read_ros_map(kRosMaps + "testmap.yaml");
  const std::vector<CellState> nc = n.cells().dense(), pc = p.cells().dense();
  ASSERT_EQ(nc.size(), pc.size());
  for (std::size_t k = 0; k < nc.size(); ++k) {
    if (pc[k] == CellState::Free) {
      EXPECT_EQ(nc[k], CellState::Occupied);
    } else if (pc[k] == CellState::Occupied) {
      EXPECT_EQ(nc[k], CellState::Free);
    }
  }
}

void expect_format_error(const std::string& yaml, const std::string& needle) {
  SCOPED_TRACE(yaml);
  test::expect_engine_error([&] { parse_ros_map_yaml(yaml); }, ErrorCode::InvalidFormat, needle);
}

TEST(RosMapIo, MalformedYamlNamesTheProblem) {
  expect_format_error("resolution: 0.1\norigin: [0, 0, 0]\n", "missing 'image'");
  expect_format_error("image: a.pgm\norigin: [0, 0, 0]\n", "missing 'resolution'");
  expect_format_error("image: a.pgm\nresolution: 0.1\n", "missing 'origin'");
  expect_format_error("image: a.pgm\nresolution: 0\norigin: [0, 0, 0]\n", "resolution");
  expect_format_error("image: a.pgm\nresolution: nan\norigin: [0, 0, 0]\n", "resolution");
  expect_format_error("image: a.pgm\nresolution: abc\norigin: [0, 0, 0]\n", "not a number");
  expect_format_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0]\n", "three values");
  expect_format_error("image: a.pgm\nresolution: 0.1\norigin: 0, 0, 0\n", "list");
  expect_format_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: raw\n", "not supported");
  expect_format_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 2\n", "negate");
  expect_format_error("just some text\n", "not 'key: value'");
  expect_format_error("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n", "thresholds");
}

TEST(RosMapIo, CommentsAndQuotesAreAccepted) {
  const RosMapInfo i = parse_ros_map_yaml(
      "# a map\nimage: \"my map.pgm\"  # the image\nresolution: 0.05\norigin: [-1.5, 2, 0.0]\nmode: 'trinary'\n");
  EXPECT_EQ(i.image, "my map.pgm");
  EXPECT_DOUBLE_EQ(i.resolution, 0.05);
  EXPECT_DOUBLE_EQ(i.origin[0], -1.5);
}

TEST(RosMapIo, BadImagesGiveClearErrors) {
  TempDir dir;
  const std::string yaml = "resolution: 0.1\norigin: [0, 0, 0]\n";
  dir.write("missing.yaml", "image: nothere.pgm\n" + yaml);
  dir.write("text.yaml", "image: text.pgm\n" + yaml);
  dir.write("text.pgm", "hello, I am not an image");
  dir.write("trunc.yaml", "image: trunc.pgm\n" + yaml);
  dir.write("trunc.pgm", "P5\n10 10\n255\n" + std::string(40, '\xfe'));
  dir.write("huge.yaml", "image: huge.pgm\n" + yaml);
  dir.write("huge.pgm", "P5\n100000 100000\n255\n" + std::string(10, '\0'));
  dir.write("empty.yaml", "image: empty.pgm\n" + yaml);
  dir.write("empty.pgm", "");
  // Found by fuzzing: sides whose product overflows a 64-bit integer.
  dir.write("overflow.yaml", "image: overflow.pgm\n" + yaml);
  dir.write("overflow.pgm", "P5\n4042322160 4042322160\n255\n" + std::string(10, '\0'));
  auto code_of = [&](const std::string& name) {
    try {
      read_ros_map(dir.file(name));
    } catch (const EngineError& e) {
      return e.code();
    }
    return ErrorCode::IoError;  // no error: the test below fails on it
  };
  EXPECT_EQ(code_of("missing.yaml"), ErrorCode::NotFound);
  EXPECT_EQ(code_of("text.yaml"), ErrorCode::InvalidFormat);
  EXPECT_EQ(code_of("trunc.yaml"), ErrorCode::InvalidFormat);
  EXPECT_EQ(code_of("huge.yaml"), ErrorCode::TooLarge);
  EXPECT_EQ(code_of("empty.yaml"), ErrorCode::InvalidFormat);
  EXPECT_EQ(code_of("overflow.yaml"), ErrorCode::TooLarge);
  EXPECT_EQ(code_of("nope.yaml"), ErrorCode::NotFound);
}

// A real map's rock and unknown ground take no memory: the tiles stored are exactly those
// holding more than one state.
TEST(RosMapIo, StoresOnlyTheTilesOfARealMapThatHoldMoreThanOneState) {
  const OccupancyGrid g = read_ros_map(kRosMaps + "turtlebot3_world.yaml");  // testmap is one tile
  const std::vector<CellState> cells = g.cells().dense();
  constexpr int kSide = TiledField<CellState>::kSide;
  std::size_t mixed = 0, tiles = 0;
  for (int ty = 0; ty * kSide < g.height(); ++ty) {
    for (int tx = 0; tx * kSide < g.width(); ++tx, ++tiles) {
      const CellState first = cells[static_cast<std::size_t>(g.index({tx * kSide, ty * kSide}))];
      bool one = true;
      for (int y = ty * kSide; y < std::min(g.height(), (ty + 1) * kSide); ++y) {
        for (int x = tx * kSide; x < std::min(g.width(), (tx + 1) * kSide); ++x) one = one && cells[static_cast<std::size_t>(g.index({x, y}))] == first;
      }
      mixed += !one;
    }
  }
  EXPECT_EQ(g.cells().stored_tiles(), mixed);
  EXPECT_LT(mixed, tiles);  // some tiles are all one state
  EXPECT_GT(g.count(CellState::Unknown), 0);
}

}  // namespace
}  // namespace drift
