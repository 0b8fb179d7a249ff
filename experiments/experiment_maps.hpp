#pragma once
// The maps an experiment runs on: grid files read as they are, point clouds imported with
// the default import parameters (the paper's full pipeline: cloud -> grid -> plan).
#include <string>

#include "experiments/experiment_types.hpp"

namespace drift::experiments {

// Throws EngineError as the readers and the import do.
ExperimentMap load_experiment_map(const std::string& path);

// The showcase route: the free cells of the largest region nearest to the map's lower-left
// and upper-right corners, one long route across the map like the paper's figures.
void choose_showcase(ExperimentMap& map);

}  // namespace drift::experiments
