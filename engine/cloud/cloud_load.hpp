#pragma once
// A cloud file read into memory with PCL's PCD or PLY reader (any fields; its float x, y, z
// are found), its header checked first. The raw scan is the largest thing an import holds:
// it stays in PCL's buffer, read in place, until released.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/cloud/voxel_thinning.hpp"

namespace pcl {
struct PCLPointCloud2;
}

namespace drift {

class LoadedCloud {
 public:
  // Throws EngineError: NotFound, InvalidFormat (unreadable, no float x, y, z), TooLarge.
  LoadedCloud(const std::string& path, std::int64_t max_points);
  ~LoadedCloud();
  LoadedCloud(const LoadedCloud&) = delete;
  LoadedCloud& operator=(const LoadedCloud&) = delete;

  RawPoints points() const;  // empty once released
  const std::vector<std::string>& fields() const { return fields_; }
  void release();

 private:
  std::unique_ptr<pcl::PCLPointCloud2> blob_;
  std::vector<std::string> fields_;
  std::size_t offset_[3] = {0, 0, 0};
};

}  // namespace drift
