#include "engine/cloud/cloud_load.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <filesystem>
#include <fstream>

#include "engine/cloud/cloud_file_checks.hpp"
#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

// PCL's readers print and return a negative code on failure; some also throw. Reads into
// `blob` in place: the raw scan is the largest thing an import holds.
void load(const std::string& path, std::int64_t max_points, pcl::PCLPointCloud2& blob) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "': no such file");
  }
  if (std::filesystem::file_size(path, ec) == 0) bad_cloud_file(path, "the file is empty");
  std::string magic(4, '\0');
  {
    std::ifstream in(path, std::ios::binary);
    in.read(magic.data(), 4);
    magic.resize(static_cast<std::size_t>(in.gcount()));
  }
  int rc = -1;
  try {
    if (magic.rfind("ply", 0) == 0) {
      check_ply_header(path, max_points);
      pcl::PLYReader reader;
      rc = reader.read(path, blob);
    } else {
      // Check the header, and its point count before PCL allocates for it. (PCL's own
      // readHeader reads far more than the header: 158 MB for a 146 MB file, measured.)
      check_pcd_header(path, max_points);
      pcl::PCDReader reader;
      rc = reader.read(path, blob);
    }
  } catch (const EngineError&) {
    throw;
  } catch (const std::exception& e) {
    bad_cloud_file(path, std::string("PCL could not read it: ") + e.what());
  }
  if (rc < 0) bad_cloud_file(path, "PCL could not read it (truncated, corrupt, or not a point cloud)");
  const std::int64_t n = static_cast<std::int64_t>(blob.width) * blob.height;
  if (n > max_points) {
    throw EngineError(ErrorCode::TooLarge, "'" + path + "' holds " + std::to_string(n) + " points, over the limit");
  }
  if (static_cast<std::int64_t>(blob.data.size()) < n * static_cast<std::int64_t>(blob.point_step)) {
    bad_cloud_file(path, "it holds fewer points than its header says");
  }
}

}  // namespace

LoadedCloud::LoadedCloud(const std::string& path, std::int64_t max_points) : blob_(std::make_unique<pcl::PCLPointCloud2>()) {
  load(path, max_points, *blob_);
  int offset[3] = {-1, -1, -1};
  for (const auto& f : blob_->fields) {
    fields_.push_back(f.name);
    const bool single = f.datatype == pcl::PCLPointField::FLOAT32 && f.count == 1;
    if (f.name == "x" && single) offset[0] = static_cast<int>(f.offset);
    if (f.name == "y" && single) offset[1] = static_cast<int>(f.offset);
    if (f.name == "z" && single) offset[2] = static_cast<int>(f.offset);
  }
  if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0) bad_cloud_file(path, "the cloud has no float x, y, z fields");
  for (int k = 0; k < 3; ++k) offset_[k] = static_cast<std::size_t>(offset[k]);
}

LoadedCloud::~LoadedCloud() = default;

RawPoints LoadedCloud::points() const {
  RawPoints raw;
  if (!blob_) return raw;
  raw.data = blob_->data.data();
  raw.count = static_cast<std::int64_t>(blob_->width) * blob_->height;
  raw.step = blob_->point_step;
  for (int k = 0; k < 3; ++k) raw.offset[k] = offset_[k];
  return raw;
}

void LoadedCloud::release() { blob_.reset(); }

}  // namespace drift
