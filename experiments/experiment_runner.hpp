#pragma once
// run_experiments: every experiment of the report on every map, spread over
// config.threads threads. Everything but the times is deterministic: the same
// configuration gives the same rows in the same order.
#include <string>

#include "experiments/experiment_types.hpp"

namespace drift::experiments {

class ProgressObserver {
 public:
  virtual ~ProgressObserver() = default;
  // fraction of the whole run done [0, 1], with the stage now running.
  virtual void on_progress(const std::string& stage, double fraction) = 0;
};

// Throws EngineError for a bad configuration or a map that cannot be read.
ExperimentResults run_experiments(const ExperimentConfig& config, ProgressObserver* progress = nullptr);

// The seeds the runner derives per map, so a test can redo one row by hand.
std::uint64_t route_pair_seed(const ExperimentConfig& config, std::size_t map_index);
std::uint64_t dwa_pair_seed(const ExperimentConfig& config, std::size_t map_index);
std::uint64_t dwa_obstacle_seed(const ExperimentConfig& config, std::size_t map_index, int scenario);

}  // namespace drift::experiments
