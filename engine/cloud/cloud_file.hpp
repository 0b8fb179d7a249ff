#pragma once
// Writing point clouds with PCL's writers: PCD (ascii, binary, binary_compressed) or PLY,
// with an intensity or an rgb field besides x, y, z. The file is written under a temporary
// name and renamed into place.
#include <string>
#include <vector>

#include "engine/cloud/roadway_cloud.hpp"

namespace drift {

enum class CloudEncoding { PcdAscii, PcdBinary, PcdBinaryCompressed, Ply };
enum class CloudExtraField { None, Intensity, Rgb };

void write_cloud(const std::string& path, const std::vector<CloudPoint>& points, CloudEncoding encoding,
                 CloudExtraField extra = CloudExtraField::Intensity);

}  // namespace drift
