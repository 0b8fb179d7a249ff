// Clouds read a chunk at a time: the points our reader takes from a file of fixed records are
// PCL's reading of the same file, on real scans (tests/data/jinchuan) written out by PCL's own
// writers; the voxels and the import it feeds are those of the file read whole.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <tuple>

#include "engine/cloud/cloud_file.hpp"
#include "engine/cloud/cloud_import.hpp"
#include "engine/cloud/cloud_load.hpp"
#include "engine/core/cancel_token.hpp"
#include "engine/core/engine_error.hpp"
#include "tests/support/engine_error_check.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift {
namespace {

const std::string kScan = std::string(DRIFT_MAPS_DIR) + "/../tests/data/jinchuan/2025-04-21-11-04-46.pcd";

struct Xyz {
  float v[3];
};

// Every point a reader gives, over all its chunks; `chunks` counts them.
std::vector<Xyz> read_all(CloudReader& reader, int* chunks = nullptr) {
  std::vector<Xyz> out;
  RawPoints c;
  int n = 0;
  reader.rewind();
  while (reader.next(c)) {
    ++n;
    for (std::int64_t i = 0; i < c.count; ++i) {
      Xyz p;
      for (int k = 0; k < 3; ++k) std::memcpy(&p.v[k], c.data + i * static_cast<std::int64_t>(c.step) + c.offset[k], sizeof(float));
      out.push_back(p);
    }
  }
  if (chunks) *chunks = n;
  return out;
}

// Reading all of reader's points is refused as a bad file, with a message holding `why`.
void expect_refused(CloudReader& reader, const std::string& why) {
  test::expect_engine_error([&] { read_all(reader); }, ErrorCode::InvalidFormat, why);
}

CloudReadLimits whole() {
  CloudReadLimits l;
  l.whole = true;
  return l;
}

CloudReadLimits chunked(std::int64_t chunk) {
  CloudReadLimits l;
  l.chunk_points = chunk;
  return l;
}

class CloudStream : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_.emplace("cloud_stream");
    // The real scan (binary_compressed) as PCL reads it, with an intensity of its order.
    CloudReader scan(kScan, whole());
    ASSERT_FALSE(scan.streamed());
    const std::vector<Xyz> xyz = read_all(scan);
    points_ = new std::vector<CloudPoint>();
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      points_->push_back({xyz[i].v[0], xyz[i].v[1], xyz[i].v[2], static_cast<float>(i % 256) / 255.0f});
    }
    write_cloud(file("scan.pcd"), *points_, CloudEncoding::PcdBinary);
    write_cloud(file("scan.ply"), *points_, CloudEncoding::Ply);
    write_cloud(file("scan_rgb.pcd"), *points_, CloudEncoding::PcdBinary, CloudExtraField::Rgb);
    write_cloud(file("scan_ascii.pcd"), *points_, CloudEncoding::PcdAscii);
    write_cloud(file("scan_rgb_compressed.pcd"), *points_, CloudEncoding::PcdBinaryCompressed, CloudExtraField::Rgb);
    write_other_plys();
  }
  // PCL writes PLY binary in this machine's order and ASCII only without other elements: an
  // ASCII PLY with an element before its vertices, and a big-endian one, written here.
  static void write_other_plys() {
    const std::string head = "element info 2\nproperty uchar a\nelement vertex " + std::to_string(points_->size()) +
                             "\nproperty float intensity\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    std::ofstream text(file("scan_ascii.ply"), std::ios::binary), big(file("scan_big.ply"), std::ios::binary);
    text << "ply\nformat ascii 1.0\n" << head << "7\n9\n";
    big << "ply\nformat binary_big_endian 1.0\n" << head;
    big.put(7).put(9);
    char number[160];
    for (const CloudPoint& p : *points_) {
      std::snprintf(number, sizeof number, "%.9g %.9g %.9g %.9g\n", p.intensity, p.x, p.y, p.z);
      text << number;
      for (const float v : {p.intensity, p.x, p.y, p.z}) {
        std::uint8_t b[4];
        std::memcpy(b, &v, 4);
        big.put(static_cast<char>(b[3])).put(static_cast<char>(b[2])).put(static_cast<char>(b[1])).put(static_cast<char>(b[0]));
      }
    }
  }
  static void TearDownTestSuite() {
    delete points_;
    dir_.reset();
  }
  static std::string file(const std::string& name) { return dir_->file(name); }

  static inline std::optional<test::ScopedDir> dir_;
  static inline std::vector<CloudPoint>* points_ = nullptr;
};

TEST_F(CloudStream, ChunksHoldThePointsPclReadsFromTheWholeFile) {
  for (const std::string name :
       {"scan.pcd", "scan.ply", "scan_rgb.pcd", "scan_ascii.pcd", "scan_rgb_compressed.pcd", "scan_ascii.ply", "scan_big.ply", "real"}) {
    const std::string path = name == "real" ? kScan : file(name);  // the real scan as it was recorded
    CloudReader pcl(path, whole());
    CloudReader ours(path, chunked(7001));
    EXPECT_FALSE(pcl.streamed()) << name;
    EXPECT_TRUE(ours.streamed()) << name;
    EXPECT_EQ(ours.fields(), pcl.fields()) << name;
    ASSERT_EQ(ours.count(), pcl.count()) << name;
    int chunks = 0;
    const std::vector<Xyz> a = read_all(pcl), b = read_all(ours, &chunks);
    EXPECT_EQ(chunks, static_cast<int>((points_->size() + 7000) / 7001)) << name;
    ASSERT_EQ(a.size(), points_->size()) << name;
    ASSERT_EQ(b.size(), a.size()) << name;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) differ += std::memcmp(a[i].v, b[i].v, sizeof a[i].v) != 0;
    EXPECT_EQ(differ, 0u) << name;
    // A second pass reads the same.
    EXPECT_EQ(read_all(ours).size(), a.size()) << name;
  }
}

// A voxel's sums hold 2^24 points (each where in the voxel it lies, in 256ths of the leaf):
// that many in one voxel give its centroid, one more is refused, never a wrapped sum. One
// point read over and over (a record step of 0), in chunks.
TEST_F(CloudStream, AVoxelHoldsUpTo2To24PointsAndOneMoreIsRefused) {
  const float p[3] = {12.34f, -5.67f, 1.5f};
  RawPoints raw;
  raw.data = reinterpret_cast<const std::uint8_t*>(p);
  raw.step = 0;
  raw.offset[0] = 0, raw.offset[1] = 4, raw.offset[2] = 8;
  raw.count = std::int64_t{1} << 24;
  PointsInMemory full(raw, 4'000'000);
  const VoxelCloud v = thin_to_voxels(full, 0.1, Box3{}, nullptr);
  ASSERT_EQ(v.points.size(), 1u);
  EXPECT_EQ(v.counts[0], std::uint32_t{1} << 24);
  EXPECT_NEAR(v.points[0].x, p[0], 0.0004);
  EXPECT_NEAR(v.points[0].y, p[1], 0.0004);
  EXPECT_NEAR(v.points[0].z, p[2], 0.0004);
  raw.count += 1;
  PointsInMemory over(raw, 4'000'000);
  test::expect_engine_error([&] { thin_to_voxels(over, 0.1, Box3{}, nullptr); }, ErrorCode::InvalidArgument, "points lie in one voxel");
}

TEST_F(CloudStream, VoxelsThinnedInChunksAreTheVoxelsThinnedWhole) {
  RawPoints raw;
  raw.data = reinterpret_cast<const std::uint8_t*>(points_->data());
  raw.count = static_cast<std::int64_t>(points_->size());
  raw.step = sizeof(CloudPoint);
  raw.offset[0] = 0, raw.offset[1] = 4, raw.offset[2] = 8;
  const Box3 all;
  const VoxelCloud ref = thin_to_voxels(raw, 0.1, all, nullptr);
  ASSERT_GT(ref.keys.size(), 10000u);
  // The chunks merge into a run held in blocks: of 1,000 voxels, a block ends inside each merge.
  for (std::int64_t chunk : {997, 50000}) {
    PointsInMemory in_chunks(raw, chunk);
    ThinningCounts counts;
    ThinningLimits limits;
    limits.run_block = chunk == 997 ? 1000 : limits.run_block;
    const VoxelCloud v = thin_to_voxels(in_chunks, 0.1, all, &counts, limits);
    EXPECT_EQ(counts.kept, raw.count) << chunk;
    EXPECT_EQ(v.keys, ref.keys) << chunk;
    EXPECT_EQ(v.counts, ref.counts) << chunk;
    ASSERT_EQ(v.points.size(), ref.points.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < v.points.size(); ++i) differ += std::memcmp(&v.points[i], &ref.points[i], sizeof(ScanPoint)) != 0;
    EXPECT_EQ(differ, 0u) << chunk;
  }
}

TEST_F(CloudStream, AnImportReadInChunksIsTheImportReadWhole) {
  ImportParams in_chunks, at_once;
  in_chunks.read.chunk_points = 10000;
  at_once.read.whole = true;
  const ImportResult a = import_cloud(file("scan.pcd"), in_chunks), b = import_cloud(file("scan.pcd"), at_once);
  EXPECT_TRUE(a.report.streamed);
  EXPECT_FALSE(b.report.streamed);
  ASSERT_EQ(a.grid.width(), b.grid.width());
  ASSERT_EQ(a.grid.height(), b.grid.height());
  EXPECT_EQ(a.grid.cells().dense(), b.grid.cells().dense());
  ASSERT_EQ(a.report.stages.size(), b.report.stages.size());
  for (std::size_t i = 0; i < a.report.stages.size(); ++i) EXPECT_EQ(a.report.stages[i].points, b.report.stages[i].points) << a.report.stages[i].name;
  EXPECT_GT(a.report.free_cells, 10000);
}

TEST_F(CloudStream, AFileCutShortWhileReadIsRefused) {
  const std::pair<std::string, std::string> files[] = {{file("scan.pcd"), "fewer points than its header says"},
                                                       {kScan, "its compressed data is shorter than its header says"}};
  for (const auto& [from, why] : files) {
    const std::string cut = file("cut.pcd");
    std::filesystem::remove(cut);
    std::filesystem::copy_file(from, cut);
    CloudReader reader(cut, chunked(10000));
    std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2);
    expect_refused(reader, why);
  }
}

// A compressed block is checked as it is decompressed: one that refers back before its
// start, or holds more than its header says, is refused; a good one reads as PCL reads it.
TEST_F(CloudStream, ACompressedBlockIsCheckedAsItIsRead) {
  auto write = [&](const std::string& name, const std::vector<std::uint8_t>& block, std::uint32_t decompressed) {
    std::ofstream out(file(name), std::ios::binary);
    out << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n";
    const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(block.size()), decompressed};
    out.write(reinterpret_cast<const char*>(sizes), sizeof sizes);
    out.write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(block.size()));
    return file(name);
  };
  // The two x (1.0f twice), the two y (2.0f, then 1.0f again by a back-reference of 4 bytes
  // 12 back) and the two z (0.5f twice: a literal, then a reference to it).
  const float one = 1.0f, two = 2.0f, half = 0.5f;
  std::vector<std::uint8_t> block{7};  // a literal of 8 bytes: 1.0f, 1.0f
  for (int k = 0; k < 2; ++k) block.insert(block.end(), reinterpret_cast<const std::uint8_t*>(&one), reinterpret_cast<const std::uint8_t*>(&one) + 4);
  block.push_back(3);  // a literal of 4 bytes: 2.0f
  block.insert(block.end(), reinterpret_cast<const std::uint8_t*>(&two), reinterpret_cast<const std::uint8_t*>(&two) + 4);
  block.insert(block.end(), {(2 << 5) | 0, 11});  // 4 bytes from 12 back: 1.0f
  block.push_back(3);  // a literal of 4 bytes: 0.5f
  block.insert(block.end(), reinterpret_cast<const std::uint8_t*>(&half), reinterpret_cast<const std::uint8_t*>(&half) + 4);
  block.insert(block.end(), {(2 << 5) | 0, 3});  // 4 bytes from 4 back: 0.5f
  CloudReader pcl(write("good.pcd", block, 24), whole()), ours(file("good.pcd"), chunked(1));
  EXPECT_TRUE(ours.streamed());
  const std::vector<Xyz> a = read_all(pcl), b = read_all(ours);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(std::memcmp(a[i].v, b[i].v, sizeof a[i].v), 0) << i;
  EXPECT_EQ(b[1].v[1], 1.0f);
  EXPECT_EQ(b[1].v[2], 0.5f);
  const std::pair<std::vector<std::uint8_t>, std::string> bad[] = {
      {{(2 << 5) | 0, 3}, "refers back before its start"},
      {{31}, "holds more than its header says"},
  };
  for (const auto& [data, why] : bad) {
    std::vector<std::uint8_t> padded = data;
    padded.resize(40, 0);
    CloudReader reader(write("bad.pcd", padded, 24), chunked(2));
    expect_refused(reader, why);
  }
}

// An ASCII PCD's lines, read in chunks: a bad number, a line short of the header's fields, or
// too few lines is refused naming the line; blank lines, a last line without its newline,
// CRLF ends and a leading '+' are read as PCL reads them.
TEST_F(CloudStream, AsciiLinesAreCheckedAsTheyAreRead) {
  const std::string header = "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n";
  auto write = [&](const std::string& name, const std::string& body) {
    std::ofstream(file(name), std::ios::binary) << header << body;
    return file(name);
  };
  const std::string good = write("good.pcd", "1.5 -2 +3e-1 7\r\n\n  4 5 6 8\r\nnan 0.25 1 9");
  CloudReader pcl(good, whole()), ours(good, chunked(2));
  EXPECT_TRUE(ours.streamed());
  const std::vector<Xyz> a = read_all(pcl), b = read_all(ours);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(a[i].v[k])) EXPECT_TRUE(std::isnan(b[i].v[k])) << i << " " << k;
      else EXPECT_EQ(a[i].v[k], b[i].v[k]) << i << " " << k;
    }
  }
  EXPECT_EQ(b[0].v[2], 0.3f);
  const std::pair<std::string, std::string> bad[] = {
      {"1 2 3 4\n1 2 x3 4\n1 2 3 4\n", "data line 2: 'x3' is not a number for z"},
      {"1 2 3 4\n1 2 3\n1 2 3 4\n", "data line 2 holds 3 numbers; the header's fields have 4"},
      {"1 2 3 4\n1 2 3 4\n", "fewer points than its header says"},
      {"1 2 3 4\n1e99 2 3 4\n1 2 3 4\n", "data line 2: '1e99' is not a number for x"},
  };
  for (const auto& [body, why] : bad) {
    CloudReader reader(write("bad.pcd", body), chunked(2));
    expect_refused(reader, why);
  }
}

TEST_F(CloudStream, LimitsHoldForEachWayOfReading) {
  auto code_and_message = [](const std::string& path, const ImportParams& p) {
    try {
      (void)import_cloud(path, p);
    } catch (const EngineError& e) {
      return std::pair<std::optional<ErrorCode>, std::string>(e.code(), e.what());
    }
    return std::pair<std::optional<ErrorCode>, std::string>(std::nullopt, "imported");
  };
  ImportParams streamed;
  streamed.read.max_streamed_points = 1000;
  auto [code, message] = code_and_message(file("scan.pcd"), streamed);
  EXPECT_EQ(code, ErrorCode::TooLarge);
  EXPECT_NE(message.find("over the limit of 1000 for a file read in chunks"), std::string::npos) << message;
  // A file read whole is held to the whole-read limit, streamed or not.
  ImportParams held;
  held.read.max_whole_points = 1000;
  held.read.whole = true;
  std::tie(code, message) = code_and_message(file("scan.pcd"), held);
  EXPECT_EQ(code, ErrorCode::TooLarge);
  EXPECT_NE(message.find("over the limit of 1000 for a file read whole"), std::string::npos) << message;
  // Read in chunks, the voxels held are.
  held.read.whole = false;
  std::tie(code, message) = code_and_message(file("scan.pcd"), held);
  EXPECT_EQ(code, ErrorCode::TooLarge);
  EXPECT_NE(message.find("more than 1000 voxels"), std::string::npos) << message;
}

class CancelAt : public ImportObserver {
 public:
  CancelAt(CancelToken& t, int calls) : token_(t), left_(calls) {}
  void on_progress(const std::string& stage, double fraction) override {
    stage_ = stage;
    fraction_ = fraction;
    if (--left_ == 0) token_.cancel();
  }
  std::string stage_;
  double fraction_ = 0;

 private:
  CancelToken& token_;
  int left_;
};

TEST_F(CloudStream, ProgressComesEachChunkAndCancelStopsBetweenThem) {
  ImportParams p;
  p.read.chunk_points = 10000;
  CancelToken token;
  CancelAt obs(token, 5);  // load, then four chunks of the first pass
  const ImportResult r = import_cloud(file("scan.pcd"), p, &obs, &token);
  EXPECT_EQ(r.status, ImportStatus::Cancelled);
  EXPECT_EQ(obs.stage_, "downsample");
  EXPECT_GT(obs.fraction_, 0.05);
  EXPECT_LT(obs.fraction_, 0.25);
}

}  // namespace
}  // namespace drift
