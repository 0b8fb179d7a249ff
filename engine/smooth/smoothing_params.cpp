#include "engine/smooth/smoothing_params.hpp"

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {

void SmoothingParams::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, what);
  };
  require(manual_degree >= 3 && manual_degree <= 5, "smoothing degree k must be 3, 4 or 5");
  require(std::isfinite(manual_s) && manual_s >= 0.0, "smoothing factor s must be a finite number >= 0");
  require(std::isfinite(max_deviation_m) && max_deviation_m >= 0.0 && max_deviation_m <= 100.0,
          "max_deviation_m must be in [0, 100] m");
  require(std::isfinite(sample_spacing_m) && sample_spacing_m >= 0.0 && sample_spacing_m <= 10.0,
          "sample_spacing_m must be in [0, 10] m");
  require(max_refits >= 1 && max_refits <= 100, "max_refits must be in 1..100");
  weights.validate();
}

}  // namespace drift
