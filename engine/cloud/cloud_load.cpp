#include "engine/cloud/cloud_load.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <utility>

#include "engine/cloud/cloud_file_checks.hpp"
#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

bool is_ply(const std::string& path) {
  std::string magic(4, '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(magic.data(), 4);
  magic.resize(static_cast<std::size_t>(in.gcount()));
  return magic.rfind("ply", 0) == 0;
}

void too_many(const std::string& path, std::int64_t n, std::int64_t limit, const char* how) {
  throw EngineError(ErrorCode::TooLarge, "'" + path + "' holds " + std::to_string(n) + " points, over the limit of " +
                                             std::to_string(limit) + " for a file " + how);
}

// PCL's readers print and return a negative code on failure; some also throw. Reads into
// `blob` in place.
void read_whole(const std::string& path, bool ply, pcl::PCLPointCloud2& blob) {
  int rc = -1;
  try {
    if (ply) {
      pcl::PLYReader reader;
      rc = reader.read(path, blob);
    } else {
      pcl::PCDReader reader;
      rc = reader.read(path, blob);
    }
  } catch (const std::exception& e) {
    bad_cloud_file(path, std::string("PCL could not read it: ") + e.what());
  }
  if (rc < 0) bad_cloud_file(path, "PCL could not read it (truncated, corrupt, or not a point cloud)");
}

}  // namespace

CloudReader::CloudReader(const std::string& path, const CloudReadLimits& limits) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "': no such file");
  }
  if (std::filesystem::file_size(path, ec) == 0) bad_cloud_file(path, "the file is empty");
  // The header is checked, and its point count, before PCL allocates for it. (PCL's own
  // readHeader reads far more than the header: 158 MB for a 146 MB file, measured.)
  const bool ply = is_ply(path);
  const std::int64_t most = std::max(limits.max_whole_points, limits.max_streamed_points);
  const CloudLayout layout = ply ? check_ply_header(path, most) : check_pcd_header(path, most);
  if ((layout.fixed_records || layout.text_lines || layout.compressed_block) && !limits.whole) {
    if (layout.points > limits.max_streamed_points) too_many(path, layout.points, limits.max_streamed_points, "read in chunks");
    count_ = layout.points;
    fields_ = layout.fields;
    text_ = layout.text_lines;
    compressed_ = layout.compressed_block;
    if (text_ || compressed_) {
      // Parsed, or gathered from the block, into float x, y, z records.
      step_ = 3 * sizeof(float);
      for (int k = 0; k < 3; ++k) {
        offset_[k] = k * sizeof(float);
        xyz_number_[k] = layout.xyz_number[k];
        field_at_[k] = static_cast<std::uint64_t>(layout.points) * layout.xyz[k];
      }
      numbers_ = layout.numbers;
      lines_before_ = layout.lines_before;
      compressed_bytes_ = layout.compressed;
      decompressed_bytes_ = layout.decompressed;
    } else {
      step_ = layout.step;
      for (int k = 0; k < 3; ++k) offset_[k] = layout.xyz[k];
      big_endian_ = layout.big_endian;
    }
    data_offset_ = layout.data_offset;
    chunk_ = std::max<std::int64_t>(1, limits.chunk_points);
    streamed_ = true;
    file_.open(path, std::ios::binary);
    if (!file_) throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "'");
    return;
  }
  if (layout.points > limits.max_whole_points) too_many(path, layout.points, limits.max_whole_points, "read whole");
  blob_ = std::make_unique<pcl::PCLPointCloud2>();
  read_whole(path, ply, *blob_);
  count_ = static_cast<std::int64_t>(blob_->width) * blob_->height;
  if (count_ > limits.max_whole_points) too_many(path, count_, limits.max_whole_points, "read whole");
  step_ = blob_->point_step;
  if (static_cast<std::int64_t>(blob_->data.size()) < count_ * static_cast<std::int64_t>(step_)) {
    bad_cloud_file(path, "it holds fewer points than its header says");
  }
  int offset[3] = {-1, -1, -1};
  for (const auto& f : blob_->fields) {
    fields_.push_back(f.name);
    const bool single = f.datatype == pcl::PCLPointField::FLOAT32 && f.count == 1;
    const int axis = axis_of(f.name);
    if (axis >= 0 && single) offset[axis] = static_cast<int>(f.offset);
  }
  if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0) bad_cloud_file(path, "the cloud has no float x, y, z fields");
  for (int k = 0; k < 3; ++k) offset_[k] = static_cast<std::size_t>(offset[k]);
}

CloudReader::~CloudReader() = default;

void CloudReader::rewind() {
  given_ = false;
  at_ = 0;
  text_buffer_.clear();
  text_at_ = 0;
  lines_ = 0;
  axes_.clear();
}

bool CloudReader::next(RawPoints& chunk) {
  chunk = {};
  chunk.step = step_;
  for (int k = 0; k < 3; ++k) chunk.offset[k] = offset_[k];
  if (blob_) {
    if (given_ || count_ == 0) return false;
    given_ = true;
    chunk.data = blob_->data.data();
    chunk.count = count_;
    return true;
  }
  if (at_ >= count_) return false;
  const std::int64_t n = std::min(chunk_, count_ - at_);
  const auto bytes = static_cast<std::size_t>(n) * step_;
  if (buffer_.size() < bytes) buffer_.resize(bytes);
  if (text_ || compressed_) {
    if (text_) read_text_chunk(n);
    else read_compressed_chunk(n);
    chunk.data = buffer_.data();
    chunk.count = n;
    at_ += n;
    return true;
  }
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(data_offset_ + static_cast<std::uint64_t>(at_) * step_));
  file_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(bytes));
  if (file_.gcount() != static_cast<std::streamsize>(bytes)) bad_cloud_file(path_, "it holds fewer points than its header says");
  if (big_endian_) {
    for (std::int64_t i = 0; i < n; ++i) {
      for (const std::size_t at : offset_) {
        std::uint8_t* v = buffer_.data() + static_cast<std::size_t>(i) * step_ + at;
        std::swap(v[0], v[3]);
        std::swap(v[1], v[2]);
      }
    }
  }
  chunk.data = buffer_.data();
  chunk.count = n;
  at_ += n;
  return true;
}

namespace {

constexpr std::size_t kTextBlock = std::size_t{1} << 20;  // read at a time
// The header allows 64 fields of up to 4096 numbers each: lines of a few MB, not longer.
constexpr std::size_t kLongestLine = std::size_t{8} << 20;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

bool CloudReader::next_line(std::string_view& line) {
  for (;;) {
    const std::size_t end = text_buffer_.find('\n', text_at_);
    if (end != std::string::npos) {
      line = std::string_view(text_buffer_).substr(text_at_, end - text_at_);
      text_at_ = end + 1;
      return true;
    }
    text_buffer_.erase(0, text_at_);
    text_at_ = 0;
    if (text_buffer_.size() > kLongestLine) {
      bad_cloud_file(path_, "data line " + std::to_string(lines_ + 1) + " is longer than " + std::to_string(kLongestLine) + " bytes");
    }
    if (lines_ == 0 && text_buffer_.empty()) {
      file_.clear();
      file_.seekg(static_cast<std::streamoff>(data_offset_));
    }
    const std::size_t had = text_buffer_.size();
    text_buffer_.resize(had + kTextBlock);
    file_.read(text_buffer_.data() + had, static_cast<std::streamsize>(kTextBlock));
    text_buffer_.resize(had + static_cast<std::size_t>(file_.gcount()));
    if (text_buffer_.size() == had) {  // the end of the file: a last line without its newline
      if (had == 0) return false;
      line = std::string_view(text_buffer_);
      text_at_ = had;
      return true;
    }
  }
}

void CloudReader::read_text_chunk(std::int64_t n) {
  for (std::string_view line; lines_ < lines_before_; ++lines_) {
    if (!next_line(line)) bad_cloud_file(path_, "it holds fewer elements than its header says");
  }
  for (std::int64_t k = 0; k < n;) {
    std::string_view line;
    if (!next_line(line)) bad_cloud_file(path_, "it holds fewer points than its header says");
    ++lines_;
    const char *p = line.data(), *end = p + line.size();
    std::size_t number = 0;
    float xyz[3] = {0.0f, 0.0f, 0.0f};
    for (;;) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end) break;
      const char* from = p;
      while (p < end && !is_blank(*p)) ++p;
      for (int a = 0; a < 3; ++a) {
        if (number != xyz_number_[a]) continue;
        const char* at = from + (*from == '+');
        const auto [stop, ec] = std::from_chars(at, p, xyz[a]);
        if (ec != std::errc() || stop != p) {
          bad_cloud_file(path_, "data line " + std::to_string(lines_) + ": '" + std::string(from, std::min<std::size_t>(24, static_cast<std::size_t>(p - from))) +
                                    "' is not a number for " + std::string(1, "xyz"[a]));
        }
      }
      ++number;
    }
    if (number == 0) continue;  // a blank line
    if (number != numbers_) {
      bad_cloud_file(path_, "data line " + std::to_string(lines_) + " holds " + std::to_string(number) + " numbers; the header's fields have " +
                                std::to_string(numbers_));
    }
    std::memcpy(buffer_.data() + static_cast<std::size_t>(k) * sizeof xyz, xyz, sizeof xyz);
    ++k;
  }
}

void CloudReader::read_compressed_chunk(std::int64_t n) {
  if (axes_.empty()) {
    for (int k = 0; k < 3; ++k) {
      axes_.emplace_back(path_, data_offset_, compressed_bytes_, decompressed_bytes_);
      axes_.back().skip(field_at_[k]);
    }
  }
  const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(float);
  if (axis_values_.size() < bytes) axis_values_.resize(bytes);
  for (int k = 0; k < 3; ++k) {
    axes_[static_cast<std::size_t>(k)].read(axis_values_.data(), bytes);
    for (std::int64_t i = 0; i < n; ++i) {
      std::memcpy(buffer_.data() + static_cast<std::size_t>(i) * step_ + offset_[k], axis_values_.data() + static_cast<std::size_t>(i) * sizeof(float),
                  sizeof(float));
    }
  }
}

void CloudReader::release() {
  blob_.reset();
  buffer_ = {};
  text_buffer_ = {};
  axes_.clear();
  axis_values_ = {};
  count_ = 0;
}

}  // namespace drift
