#include "engine/cloud/cloud_load.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <filesystem>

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
  if (layout.fixed_records && !limits.whole) {
    if (layout.points > limits.max_streamed_points) too_many(path, layout.points, limits.max_streamed_points, "read in chunks");
    count_ = layout.points;
    fields_ = layout.fields;
    step_ = layout.step;
    for (int k = 0; k < 3; ++k) offset_[k] = layout.xyz[k];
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
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(data_offset_ + static_cast<std::uint64_t>(at_) * step_));
  file_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(bytes));
  if (file_.gcount() != static_cast<std::streamsize>(bytes)) bad_cloud_file(path_, "it holds fewer points than its header says");
  chunk.data = buffer_.data();
  chunk.count = n;
  at_ += n;
  return true;
}

void CloudReader::release() {
  blob_.reset();
  buffer_ = {};
  count_ = 0;
}

}  // namespace drift
