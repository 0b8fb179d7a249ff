#pragma once

namespace drift {

// Keeps freed memory in the process for the next allocation, instead of handing it back to
// the kernel at once. A simulation's replans and the planners allocate and free buffers of a
// map's size (megabytes: a planning map's grids are a byte a cell each) many times a second;
// by default glibc maps each such buffer afresh and unmaps it when freed, so that every
// reuse page-faults (the mine_b controller comparison: 63 s, 11 s of it in the kernel,
// against 45 s with this; README). Buffers of up to 32 MB come from the heap and stay there;
// larger ones are mapped as before. Call once, first thing in main.
void keep_freed_memory_for_reuse();

}  // namespace drift
