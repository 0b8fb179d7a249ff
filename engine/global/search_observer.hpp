#pragma once
// SearchObserver: receives the A* frontier as it grows, in batches, for live animation.
// Lifecycle: on_batch is called zero or more times during one search, in order; the last
// batch (possibly empty) comes before search() returns. Cells in `opened` entered the open
// list for the first time; cells in `closed` were expanded. Over a search the batches add
// up to the result's counters exactly.
#include <span>

#include "engine/core/geometry.hpp"

namespace drift {

class SearchObserver {
 public:
  virtual ~SearchObserver() = default;
  virtual void on_batch(std::span<const Cell> opened, std::span<const Cell> closed) = 0;
};

}  // namespace drift
