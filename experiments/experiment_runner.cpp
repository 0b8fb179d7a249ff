#include "experiments/experiment_runner.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "experiments/dwa_table.hpp"
#include "experiments/experiment_maps.hpp"
#include "experiments/route_tables.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/nav/random_pairs.hpp"

namespace drift::experiments {

namespace {

// Reports progress with each stage weighted by its share of the expected work.
class Progress {
 public:
  Progress(ProgressObserver* observer, double total) : observer_(observer), total_(total) {}
  void add(const std::string& stage, double units) {
    if (!observer_) return;
    const std::lock_guard lock(mutex_);
    done_ += units;
    observer_->on_progress(stage, total_ > 0 ? std::min(1.0, done_ / total_) : 1.0);
  }

 private:
  ProgressObserver* observer_;
  double total_;
  double done_ = 0.0;
  std::mutex mutex_;
};

// Runs task(i, worker) for i in [0, count) on `threads` threads; rethrows the first error.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t, int)>& task) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](int worker) {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) {
      try {
        task(i, worker);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// One planner per worker and map, made when first needed (a planner holds the search
// state for its map's every cell).
class Planners {
 public:
  Planners(int workers, const std::vector<ExperimentMap>& maps) : maps_(&maps), planners_(workers) {
    for (auto& p : planners_) p.resize(maps.size());
  }
  RoutePlanner& get(int worker, std::size_t map) {
    auto& p = planners_[worker][map];
    if (!p) p = std::make_unique<RoutePlanner>(*(*maps_)[map].map);
    return *p;
  }

 private:
  const std::vector<ExperimentMap>* maps_;
  std::vector<std::vector<std::unique_ptr<RoutePlanner>>> planners_;
};

struct MapTask {
  std::size_t map;
  int index;  // pair or scenario; -1 is the showcase route
};

}  // namespace

void ExperimentConfig::validate() const {
  if (maps.empty()) throw EngineError(ErrorCode::InvalidArgument, "experiments: no map given");
  if (pairs < 0 || pairs > 100000) throw EngineError(ErrorCode::InvalidArgument, "experiments: pairs must be 0..100000");
  if (dwa_scenarios < 0 || dwa_scenarios > 10000)
    throw EngineError(ErrorCode::InvalidArgument, "experiments: DWA scenarios must be 0..10000");
  if (threads < 1 || threads > 256) throw EngineError(ErrorCode::InvalidArgument, "experiments: threads must be 1..256");
  if (!(min_pair_distance_m >= 0.0 && min_pair_distance_m < 1e6))
    throw EngineError(ErrorCode::InvalidArgument, "experiments: the pair distance must be 0..1e6 m");
}

std::uint64_t route_pair_seed(const ExperimentConfig& c, std::size_t m) { return c.seed * 1000 + m; }
std::uint64_t dwa_pair_seed(const ExperimentConfig& c, std::size_t m) { return c.seed * 1000 + 500 + m; }
std::uint64_t dwa_obstacle_seed(const ExperimentConfig& c, std::size_t m, int scenario) {
  return (c.seed * 1000 + m) * 100000 + static_cast<std::uint64_t>(scenario);
}

ExperimentResults run_experiments(const ExperimentConfig& config, ProgressObserver* observer) {
  config.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ExperimentResults res;
  res.config = config;
  const std::size_t n_maps = config.maps.size();
  // Weights: a map load ~ 20 pairs, a DWA candidate route ~ 0.2, a scenario's runs ~ 10.
  const double total = n_maps * (20.0 + (config.pairs + 1) + 8.0 * config.dwa_scenarios * 0.2 +
                                 10.0 * config.dwa_scenarios);
  Progress progress(observer, total);

  res.maps.resize(n_maps);
  parallel_for(n_maps, config.threads, [&](std::size_t m, int) {
    res.maps[m] = load_experiment_map(config.maps[m]);
    progress.add("loading maps", 20.0);
  });
  res.pictures.resize(n_maps);
  Planners planners(config.threads, res.maps);

  // Route experiments: the showcase route, then the seeded pairs, per map.
  std::vector<MapTask> tasks;
  std::vector<std::vector<std::pair<Cell, Cell>>> pairs(n_maps);
  for (std::size_t m = 0; m < n_maps; ++m) {
    pairs[m] = random_pairs(*res.maps[m].map, config.pairs, route_pair_seed(config, m),
                            config.min_pair_distance_m);
    for (int i = -1; i < static_cast<int>(pairs[m].size()); ++i) tasks.push_back({m, i});
  }
  std::vector<PairRows> route_out(tasks.size());
  parallel_for(tasks.size(), config.threads, [&](std::size_t t, int worker) {
    const auto [m, i] = tasks[t];
    const ExperimentMap& em = res.maps[m];
    const Cell a = i < 0 ? em.showcase_start : pairs[m][i].first;
    const Cell b = i < 0 ? em.showcase_goal : pairs[m][i].second;
    route_out[t] = route_rows(planners.get(worker, m), em.name, i, a, b, i < 0);
    progress.add("route experiments", 1.0);
  });
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    PairRows& r = route_out[t];
    res.heuristics.insert(res.heuristics.end(), r.heuristics.begin(), r.heuristics.end());
    res.ablation.insert(res.ablation.end(), r.ablation.begin(), r.ablation.end());
    if (r.has_smoothing && tasks[t].index >= 0) res.smoothing.push_back(r.smoothing);
    if (tasks[t].index < 0) {
      res.pictures[tasks[t].map].heuristic_routes = std::move(r.heuristic_paths);
      res.pictures[tasks[t].map].ablation_routes = std::move(r.ablation_paths);
    }
  }
  route_out.clear();

  // DWA: candidate routes, the first dwa_scenarios suitable ones per map, then the runs.
  tasks.clear();
  std::vector<std::vector<std::pair<Cell, Cell>>> candidates(n_maps);
  for (std::size_t m = 0; m < n_maps && config.dwa_scenarios > 0; ++m) {
    candidates[m] = random_pairs(*res.maps[m].map, 8 * config.dwa_scenarios, dwa_pair_seed(config, m),
                                 kDwaMinPair, kDwaMaxPair);
    for (int i = 0; i < static_cast<int>(candidates[m].size()); ++i) tasks.push_back({m, i});
  }
  std::vector<std::vector<Point2>> routes(tasks.size());
  parallel_for(tasks.size(), config.threads, [&](std::size_t t, int worker) {
    const auto [m, i] = tasks[t];
    routes[t] = dwa_candidate_route(planners.get(worker, m), candidates[m][i].first, candidates[m][i].second);
    progress.add("DWA routes", 0.2);
  });
  std::vector<DwaScenario> scenarios;
  std::vector<std::size_t> scenario_map;
  std::vector<int> per_map(n_maps, 0);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const auto [m, i] = tasks[t];
    if (routes[t].empty() || per_map[m] == config.dwa_scenarios) continue;
    const int k = per_map[m]++;
    scenarios.push_back(make_dwa_scenario(*res.maps[m].map, k, candidates[m][i].first, candidates[m][i].second,
                                          std::move(routes[t]), dwa_obstacle_seed(config, m, k)));
    scenario_map.push_back(m);
  }
  std::vector<std::vector<DwaRow>> dwa_out(scenarios.size());
  parallel_for(scenarios.size(), config.threads, [&](std::size_t t, int) {
    const std::size_t m = scenario_map[t];
    const bool traced = scenarios[t].index == 0;
    dwa_out[t] = dwa_rows(*res.maps[m].map, *res.maps[m].disc_map, res.maps[m].name, scenarios[t],
                          traced ? &res.pictures[m].dwa_traces : nullptr);
    if (traced) {
      res.pictures[m].dwa_route = scenarios[t].route;
      res.pictures[m].dwa_statics = scenarios[t].scenario.statics;
    }
    progress.add("DWA runs", 10.0);
  });
  for (auto& rows : dwa_out) res.dwa.insert(res.dwa.end(), rows.begin(), rows.end());
  progress.add("done", total);
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace drift::experiments
