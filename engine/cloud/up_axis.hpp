#pragma once
// Which way is up in a cloud: given (--up x|y|z|-x|-y|-z) or found. Found: the axis most
// planar patches face along (floors and roofs face up or down, the walls of a network of
// roadways face several ways), and of its two signs the one whose lower surfaces hold more
// points (a scanner carried along a roadway is nearer the floor than the roof). The
// import refuses the cloud later when no plausible floor is found this way up.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/cloud/voxel_thinning.hpp"

namespace drift {

struct UpAxis {
  int axis = 2;      // 0 x, 1 y, 2 z
  int sign = 1;      // +1 or -1
  bool found = false;  // detected, not given
  double votes[3] = {0, 0, 0};  // points in planar patches facing along x, y, z
  std::string name() const;     // "+z", "-y", ...
};

// "auto", or one of x y z -x -y -z (+x +y +z too); throws EngineError(InvalidArgument) otherwise.
UpAxis parse_up_axis(const std::string& text);
// `weights`: the raw points behind each (thinned) point; thinning evens out the density
// the sign is read from.
UpAxis detect_up_axis(const std::vector<ScanPoint>& points, const std::vector<std::uint32_t>& weights);
// Turns the points so the up axis is +z (a proper rotation, axes permuted and signed).
void turn_up(std::vector<ScanPoint>& points, const UpAxis& up);

}  // namespace drift
