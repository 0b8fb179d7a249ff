// DWA speed for the tracked chassis (1.0 x 0.6 m rectangle): one control cycle (five sensed
// miners predicted, the DWA with over 1,000 target velocities and a 3 s horizon at dt =
// 0.1 s, the safety layer) as a fraction of the control period (median of 500 cycles); a
// whole simulated run across mine_b, every frame kept, with no movers and with five agents,
// as a multiple of real time; the agents' own step per agent; and the footprint check's
// cost per pose against the disc's, on the same poses in the same run.
//
//   build/release/bench/drift_dwa_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "engine/grid/ros_map_io.hpp"
#include "engine/core/polyline.hpp"
#include "engine/local/dwa_planner.hpp"
#include "engine/local/safety_layer.hpp"
#include "engine/nav/scenario_generator.hpp"
#include "engine/nav/simulation.hpp"

namespace drift {
namespace {

const PlanningMap& map_named(const std::string& name) {
  static std::map<std::string, std::unique_ptr<PlanningMap>> maps;
  auto& m = maps[name];
  if (!m) m = std::make_unique<PlanningMap>(read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + name + ".yaml"), PlanningMapParams{});
  return *m;
}

// One control cycle as the simulation runs it: the five miners' tracks predicted from what
// the sensor saw of them over the last second, the DWA, and the safety layer.
void DwaCycle(benchmark::State& state) {
  const PlanningMap& map = map_named("demo");
  RobotParams robot;
  DwaParams params;
  params.v_resolution = 0.02;  // the paper's dv: 31 target speeds x 37 turn rates, over 1,000 samples
  const DwaPlanner dwa(robot, params);
  const SafetyParams safety_params;
  const SafetyLayer safety(robot, safety_params);
  MoverTracker tracker;
  const PredictionParams prediction;
  for (int k = 0; k <= 10; ++k) {  // ten sightings of each, 0.1 s apart
    for (int i = 0; i < 5; ++i) {
      Sighting s;
      s.id = i + 1;
      s.t = 0.1 * k;
      s.pose = {10.0 + i - 0.05 * k, 11.0 + 0.3 * i + 0.01 * (i - 2) * k, M_PI};
      s.radius = 0.35;
      tracker.observe(s);
    }
  }
  LocalPathField field;
  const std::vector<Point2> path{{4, 11.5}, {12, 11.0}, {20, 13.5}};
  field.build(path, {6, 11.3}, 5.5, 0.1, 3.0);
  DwaInput in;
  in.state = {{6, 11.3, 0.0}, 0.6, 0.0};
  in.sub_goal = {9, 11.2};
  in.world = &map.checker();
  in.path_field = &field;
  const int steps = static_cast<int>(std::lround(std::max(params.horizon + params.wait_check, safety_params.horizon) / robot.dt));
  std::vector<double> us;
  int samples = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    in.movers = tracker.predict(1.0, steps, robot.dt, prediction, &map.grid());
    const DwaChoice c = dwa.choose(in);
    const SafetyResult safe = safety.filter(in.state, c.v, c.w, map.checker(), in.movers);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    samples = c.samples;
    benchmark::DoNotOptimize(safe.v);
  }
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
  state.counters["samples"] = samples;
  state.counters["movers_predicted"] = static_cast<double>(in.movers.size());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["fraction_of_period"] = us[us.size() / 2] * 1e-6 / robot.dt;
}

// The run across mine_b, with no movers, and with five non-reactive agents on its route:
// two miners head-on, a vehicle at a junction, and two miners walking the same way as the
// robot ahead of it (sensed and predicted by the robot as it goes).
void WholeRun(benchmark::State& state) {
  const PlanningMap& map = map_named("mine_b");
  Scenario s;
  s.start = {4.05, 12.55, 0.0};
  s.goal = {195.95, 82.05};
  const SimulationParams params;
  const std::vector<Point2> route = Simulation::plan_global_route(map, s, params);
  if (state.range(0) == 5) {
    const double length = route_length(route);
    s.agents.push_back(miner_head_on(map, route, 0.3 * length, 1.0, 1));
    s.agents.push_back(miner_head_on(map, route, 0.7 * length, 1.2, 2));
    s.agents.push_back(vehicle_at_junction(map, route, 0.5 * length, params.robot.v_max, 3));
    for (int i = 0; i < 2; ++i) {
      AgentSpec walker = miner_head_on(map, route, (0.15 + 0.4 * i) * length, 0.6, 4 + i);
      std::reverse(walker.route.begin(), walker.route.end());
      walker.route.front() = route[route.size() / 10 * (1 + 4 * i)];
      s.agents.push_back(walker);
    }
  }
  double sim_time = 0.0, wall = 0.0;
  std::size_t frames = 0;
  RunMetrics last;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Simulation sim(map, s, params, route);
    std::vector<Frame> kept;
    while (!sim.done()) kept.push_back(sim.step());
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    last = sim.metrics();
    sim_time += last.time_s;
    frames = kept.size();
    benchmark::DoNotOptimize(kept.data());
  }
  state.counters["agents"] = static_cast<double>(s.agents.size());
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["reached"] = last.status == RunStatus::Reached;
  state.counters["at_fault"] = last.collisions_at_fault;
  state.counters["sim_s_per_run"] = sim_time / state.iterations();
  state.counters["times_real_time"] = sim_time / wall;
}

// The agents' own step (route following, sides, yielding checks) per agent and period: 20
// yielding miners and 5 vehicles walking between far-apart points of mine_b.
void AgentStep(benchmark::State& state) {
  const PlanningMap& map = map_named("mine_b");
  const AgentRouter router(map.grid(), map.clearance(), &map.penalty());
  const OccupancyGrid& g = map.grid();
  std::mt19937_64 rng(5);
  auto free_point = [&](double clearance) {
    for (;;) {
      const Cell c{static_cast<int>(rng() % g.width()), static_cast<int>(rng() % g.height())};
      if (g.is_free(c) && map.clearance().at(c) > clearance) return g.centre_of(c);
    }
  };
  std::vector<AgentSpec> specs;
  for (int i = 0; i < 25; ++i) {
    AgentSpec a;
    a.id = i + 1;
    a.kind = i < 20 ? AgentKind::Miner : AgentKind::Vehicle;
    a.speed = i < 20 ? 1.2 : 2.5;
    a.behaviour = AgentBehaviour::Yielding;
    const double need = half_width(a) + 0.3;
    a.route = {free_point(need), free_point(need), free_point(need)};
    specs.push_back(a);
  }
  AgentSet agents(specs, router);
  const Pose2 robot{100, 50, 0};
  double t = 0.0, ns = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    agents.step(t, 0.1, robot, router);
    ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    t += 0.1;
  }
  state.counters["agents"] = static_cast<double>(agents.size());
  state.counters["ns_per_agent_step"] = ns / state.iterations() / static_cast<double>(agents.size());
}

// The same 200,000 poses near walls (within 1 m) at random headings, checked with the
// rectangle and with the paper's disc (radius 0.6 m), each with the 5 cm margin.
void FootprintCheck(benchmark::State& state) {
  const PlanningMap& map = map_named("mine_b");
  const OccupancyGrid& g = map.grid();
  std::vector<Pose2> poses;
  std::mt19937_64 rng(9);
  while (poses.size() < 200000) {
    const Cell c{static_cast<int>(rng() % g.width()), static_cast<int>(rng() % g.height())};
    if (!g.is_free(c) || map.clearance().at(c) > 1.0) continue;
    const Point2 at = g.centre_of(c);
    poses.push_back({at.x, at.y, static_cast<double>(rng() % 6283) / 1000.0});
  }
  const FootprintChecker rect(g, map.clearance(), Footprint::rectangle(1.0, 0.6));
  const FootprintChecker disc(g, map.clearance(), Footprint::circle(0.6));
  double rect_ns = 0, disc_ns = 0;
  int rect_fits = 0, disc_fits = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    for (const Pose2& p : poses) rect_fits += rect.fits(p, 0.05);
    auto t1 = std::chrono::steady_clock::now();
    for (const Pose2& p : poses) disc_fits += disc.fits(p, 0.05);
    auto t2 = std::chrono::steady_clock::now();
    rect_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
    disc_ns += std::chrono::duration<double, std::nano>(t2 - t1).count();
  }
  const double n = static_cast<double>(poses.size()) * state.iterations();
  state.counters["rectangle_ns_per_pose"] = rect_ns / n;
  state.counters["disc_ns_per_pose"] = disc_ns / n;
  state.counters["ratio_rectangle_to_disc"] = rect_ns / disc_ns;
  state.counters["rectangle_fits_share"] = rect_fits / n;
  state.counters["disc_fits_share"] = disc_fits / n;
}

}  // namespace
}  // namespace drift

BENCHMARK(drift::FootprintCheck)->Iterations(5)->Unit(benchmark::kMillisecond);
BENCHMARK(drift::DwaCycle)->Iterations(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(drift::WholeRun)->Arg(0)->Arg(5)->Iterations(2)->Unit(benchmark::kMillisecond);
BENCHMARK(drift::AgentStep)->Iterations(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
