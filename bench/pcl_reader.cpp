#include "bench/pcl_reader.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

namespace drift {

long long read_cloud_with_pcl(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (pcl::io::loadPCDFile(path, cloud) < 0) return -1;
  return static_cast<long long>(cloud.size());
}

}  // namespace drift
