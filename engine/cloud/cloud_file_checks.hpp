#pragma once
// Checks of a cloud file's header before PCL reads it: PCL's readers were seen to crash or
// to allocate tens of GB on mangled headers (found by fuzz_cloud_import). Each throws
// EngineError(InvalidFormat) naming the problem, or TooLarge past the point limit.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace drift {

[[noreturn]] void bad_cloud_file(const std::string& path, const std::string& why);
// The axis a field names: x 0, y 1, z 2, any other -1.
int axis_of(const std::string& field);

// What a checked header says of where the points lie.
struct CloudLayout {
  std::int64_t points = 0;
  // Fixed records of `step` bytes from `data_offset` in the file, holding float x, y, z at
  // `xyz`: binary PCD, or a binary PLY's vertices (big-endian when `big_endian`). Such a
  // file can be read in chunks, and so can an ASCII PCD's or PLY's lines and a
  // binary_compressed PCD's block; any other (a PLY whose vertices, or an element before
  // them, have lists) only whole, by PCL.
  bool fixed_records = false;
  bool big_endian = false;
  std::uint64_t data_offset = 0;
  std::size_t step = 0;
  std::size_t xyz[3] = {0, 0, 0};
  // An ASCII PCD or PLY with float x, y, z: a line a point from `data_offset` (past
  // `lines_before` lines of the PLY's elements before its vertices), of `numbers` numbers,
  // x, y and z the numbers at `xyz_number`.
  bool text_lines = false;
  std::int64_t lines_before = 0;
  std::size_t numbers = 0;
  std::size_t xyz_number[3] = {0, 0, 0};
  // A binary_compressed PCD with float x, y, z: one LZF block of `compressed` bytes from
  // `data_offset`, `decompressed` once decompressed, holding each field's values together in
  // the fields' order (all the x, at points x xyz[0] bytes in, then all the y, ...).
  bool compressed_block = false;
  std::uint64_t compressed = 0, decompressed = 0;
  std::vector<std::string> fields;  // of a point (a PLY's vertex properties)
};

CloudLayout check_pcd_header(const std::string& path, std::int64_t max_points);
CloudLayout check_ply_header(const std::string& path, std::int64_t max_points);

}  // namespace drift
