#include "engine/cloud/cloud_file.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

template <class PointT>
int save(const std::string& path, const pcl::PointCloud<PointT>& cloud, CloudEncoding encoding) {
  switch (encoding) {
    case CloudEncoding::PcdAscii: return pcl::io::savePCDFileASCII(path, cloud);
    case CloudEncoding::PcdBinary: return pcl::io::savePCDFileBinary(path, cloud);
    case CloudEncoding::PcdBinaryCompressed: return pcl::io::savePCDFileBinaryCompressed(path, cloud);
    case CloudEncoding::Ply: return pcl::io::savePLYFileBinary(path, cloud);
  }
  return -1;
}

}  // namespace

void write_cloud(const std::string& path, const std::vector<CloudPoint>& points, CloudEncoding encoding,
                 CloudExtraField extra) {
  if (points.empty()) throw EngineError(ErrorCode::InvalidArgument, "no points to write");
  std::random_device rd;
  const std::string tmp = path + ".tmp-" + std::to_string(rd());
  int rc = -1;
  try {
    if (extra == CloudExtraField::Rgb) {
      pcl::PointCloud<pcl::PointXYZRGB> cloud;
      cloud.reserve(points.size());
      for (const CloudPoint& p : points) {
        pcl::PointXYZRGB q;
        q.x = p.x, q.y = p.y, q.z = p.z;
        const auto v = static_cast<std::uint8_t>(255.0f * std::clamp(p.intensity, 0.0f, 1.0f));
        q.r = v, q.g = v, q.b = 128;
        cloud.push_back(q);
      }
      rc = save(tmp, cloud, encoding);
    } else if (extra == CloudExtraField::Intensity) {
      pcl::PointCloud<pcl::PointXYZI> cloud;
      cloud.reserve(points.size());
      for (const CloudPoint& p : points) {
        pcl::PointXYZI q;
        q.x = p.x, q.y = p.y, q.z = p.z, q.intensity = p.intensity;
        cloud.push_back(q);
      }
      rc = save(tmp, cloud, encoding);
    } else {
      pcl::PointCloud<pcl::PointXYZ> cloud;
      cloud.reserve(points.size());
      for (const CloudPoint& p : points) cloud.push_back({p.x, p.y, p.z});
      rc = save(tmp, cloud, encoding);
    }
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw EngineError(ErrorCode::IoError, "cannot write '" + path + "': " + e.what());
  }
  std::error_code ec;
  if (rc < 0) {
    std::filesystem::remove(tmp, ec);
    throw EngineError(ErrorCode::IoError, "cannot write '" + path + "'");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw EngineError(ErrorCode::IoError, "cannot rename into '" + path + "'");
  }
}

}  // namespace drift
