#pragma once
// A cloud file's points, read a chunk at a time where its records are fixed (binary PCD, a
// binary PLY's vertices), a line a point (ASCII PCD or PLY) or in one LZF block
// (binary_compressed PCD): never held whole; else (a PLY with lists before or in its
// vertices) whole with PCL's PLY reader (any fields; its float x, y, z are found), its
// header checked first.
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/cloud/import_params.hpp"
#include "engine/cloud/lzf_stream.hpp"
#include "engine/cloud/voxel_thinning.hpp"

namespace pcl {
struct PCLPointCloud2;
}

namespace drift {

class CloudReader : public PointChunks {
 public:
  // Throws EngineError: NotFound, InvalidFormat (unreadable, no float x, y, z), TooLarge.
  CloudReader(const std::string& path, const CloudReadLimits& limits);
  ~CloudReader() override;
  CloudReader(const CloudReader&) = delete;
  CloudReader& operator=(const CloudReader&) = delete;

  std::int64_t count() const override { return count_; }
  void rewind() override;
  // Throws EngineError(InvalidFormat) when a streamed file ends before its header's count.
  bool next(RawPoints& chunk) override;
  bool streamed() const { return streamed_; }
  const std::vector<std::string>& fields() const { return fields_; }
  void release();  // frees the points read whole

 private:
  std::string path_;
  bool streamed_ = false;
  std::int64_t count_ = 0;
  std::vector<std::string> fields_;
  std::size_t step_ = 0;
  std::size_t offset_[3] = {0, 0, 0};
  // Read whole:
  std::unique_ptr<pcl::PCLPointCloud2> blob_;
  bool given_ = false;
  // Streamed:
  std::ifstream file_;
  std::uint64_t data_offset_ = 0;
  std::int64_t chunk_ = 0, at_ = 0;
  std::vector<std::uint8_t> buffer_;
  // Streamed text: the numbers on a line, which are x, y and z; the file's text read and not
  // yet parsed, from `text_at_`; the data lines read.
  bool text_ = false;
  std::int64_t lines_before_ = 0;  // a PLY's lines of elements before its vertices
  std::size_t numbers_ = 0, xyz_number_[3] = {0, 0, 0};
  bool big_endian_ = false;  // a big-endian PLY's records, turned round as they are read
  std::string text_buffer_;
  std::size_t text_at_ = 0;
  std::int64_t lines_ = 0;
  bool next_line(std::string_view& line);
  void read_text_chunk(std::int64_t n);
  // Streamed from a compressed block: a stream each for the x, the y and the z.
  bool compressed_ = false;
  std::uint64_t compressed_bytes_ = 0, decompressed_bytes_ = 0, field_at_[3] = {0, 0, 0};
  std::vector<LzfStream> axes_;
  std::vector<std::uint8_t> axis_values_;
  void read_compressed_chunk(std::int64_t n);
};

}  // namespace drift
