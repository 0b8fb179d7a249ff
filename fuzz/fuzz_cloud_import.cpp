// The point cloud import entry, through PCL's readers: the input is written as a .pcd file
// (or a .ply one when it starts with "ply") and imported with bounded sizes.
#include "engine/cloud/cloud_import.hpp"
#include "engine/core/engine_error.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = drift::fuzz::text_of(data, size);
  const bool ply = in.substr(0, 3) == "ply";
  const std::string path = drift::fuzz::scratch_file(ply ? "cloud.ply" : "cloud.pcd", in);
  drift::ImportParams params;
  params.read.max_whole_points = params.read.max_streamed_points = 200'000;
  params.read.chunk_points = 97;  // several chunks for a small file
  params.max_cells = 1'000'000;
  try {
    (void)drift::import_cloud(path, params);
  } catch (const drift::EngineError&) {
  }
  return 0;
}
