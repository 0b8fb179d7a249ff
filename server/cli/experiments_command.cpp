// `drift experiments`: the paper's experiments on the bundled maps, written as a report
// (Markdown, CSV, pictures), with a progress bar on stderr.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiments/experiment_runner.hpp"
#include "experiments/report_writer.hpp"
#include "server/cli/cli_args.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/run_command.hpp"

namespace drift::cli {

namespace {

constexpr const char* kExperimentsUsage =
    "usage: drift experiments [--maps A,B,...] [--pairs N] [--scenarios N] [--seed S]\n"
    "                         [--threads N] [--out DIR] [--quiet]\n"
    "  maps: ROS .yaml, Moving AI .map, or a .pcd/.ply cloud to import\n"
    "        (default maps/mine_a.yaml,maps/mine_b.yaml,maps/demo_cloud.pcd)\n"
    "  pairs: start/goal pairs per map (default 100); scenarios: DWA scenarios per map (50)\n"
    "  out: the report's directory (default experiments-out), report.md, csv/, pictures/\n";

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw UsageError("--maps needs at least one map file");
  return out;
}

int checked_int(const CliArgs& a, const std::string& name, int fallback, int lo, int hi) {
  return static_cast<int>(a.integer_in(name, fallback, lo, hi));
}

// A bar redrawn in place on a terminal; on a pipe or a log, a line every 10 %.
class ProgressBar : public experiments::ProgressObserver {
 public:
  explicit ProgressBar(std::ostream& err) : err_(err), tty_(isatty(STDERR_FILENO) == 1) {}
  void on_progress(const std::string& stage, double fraction) override {
    const int percent = static_cast<int>(100.0 * fraction);
    if (tty_) {
      const int filled = percent * 30 / 100;
      err_ << "\r[" << std::string(filled, '#') << std::string(30 - filled, '.') << "] " << percent << " % "
           << stage << "\x1b[K" << std::flush;
    } else if (percent / 10 > last_decile_) {
      last_decile_ = percent / 10;
      err_ << "experiments: " << percent << " % (" << stage << ")\n" << std::flush;
    }
  }
  void finish() {
    if (tty_) err_ << "\n";
  }

 private:
  std::ostream& err_;
  bool tty_;
  int last_decile_ = -1;
};

}  // namespace

int run_experiments(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_command("experiments", kExperimentsUsage, err, [&]() -> int {
    const CliArgs a(args, {"maps", "pairs", "scenarios", "seed", "threads", "out"}, {"help", "quiet"});
    if (a.has("help")) {
      out << kExperimentsUsage;
      return 0;
    }
    if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional().front() + "'");
    experiments::ExperimentConfig config;
    config.maps = split_list(a.get_or("maps", "maps/mine_a.yaml,maps/mine_b.yaml,maps/demo_cloud.pcd"));
    config.pairs = checked_int(a, "pairs", config.pairs, 1, 100000);
    config.dwa_scenarios = checked_int(a, "scenarios", config.dwa_scenarios, 0, 100000);
    config.threads = checked_int(a, "threads", config.threads, 1, 256);
    const long long seed = a.integer("seed", static_cast<long long>(config.seed));
    if (seed < 0) throw UsageError("--seed must not be negative");
    config.seed = static_cast<std::uint64_t>(seed);
    const std::string dir = a.get_or("out", "experiments-out");

    std::string command_line = "drift experiments";
    for (const std::string& s : args) command_line += " " + s;

    ProgressBar bar(err);
    experiments::ExperimentResults results =
        experiments::run_experiments(config, a.has("quiet") ? nullptr : &bar);
    bar.finish();
    const std::string report = experiments::write_report(results, dir, command_line);
    out << nlohmann::json{{"report", report}, {"elapsed_s", results.elapsed_s}}.dump() << "\n";
    return 0;
  });
}

}  // namespace drift::cli
