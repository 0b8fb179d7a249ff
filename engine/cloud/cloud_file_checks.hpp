#pragma once
// Checks of a cloud file's header before PCL reads it: PCL's readers were seen to crash or
// to allocate tens of GB on mangled headers (found by fuzz_cloud_import). Each throws
// EngineError(InvalidFormat) naming the problem, or TooLarge past the point limit.
#include <cstdint>
#include <string>

namespace drift {

[[noreturn]] void bad_cloud_file(const std::string& path, const std::string& why);
// Returns POINTS.
std::int64_t check_pcd_header(const std::string& path, std::int64_t max_points);
void check_ply_header(const std::string& path, std::int64_t max_points);

}  // namespace drift
