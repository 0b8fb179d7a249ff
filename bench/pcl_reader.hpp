#pragma once
// PCL's own reading of a PCD file, the peer the import's speed is measured against.
#include <string>

namespace drift {

// Reads the file into x, y, z points and nothing else. Returns the point count, or -1
// when PCL fails.
long long read_cloud_with_pcl(const std::string& path);

}  // namespace drift
