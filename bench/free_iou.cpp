// The free space of an imported map against a truth map (the generator's scanned ground
// truth), compared at the truth's cell centres in world coordinates: bench/import_level.sh.
//   drift_free_iou TRUTH.yaml IMPORTED.yaml|IMPORTED.tiles
#include <cstdio>
#include <exception>

#include "engine/grid/map_file.hpp"
#include "tests/support/free_iou.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: drift_free_iou TRUTH.yaml IMPORTED.yaml|IMPORTED.tiles\n");
    return 2;
  }
  try {
    constexpr std::int64_t kAnySize = std::int64_t{1} << 31;
    const drift::OccupancyGrid truth = drift::read_map_file(argv[1], kAnySize), imported = drift::read_map_file(argv[2], kAnySize);
    std::printf("truth %d x %d cells, imported %d x %d\n", truth.width(), truth.height(), imported.width(), imported.height());
    drift::test::free_iou(truth, imported);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drift_free_iou: %s\n", e.what());
    return 1;
  }
  return 0;
}
