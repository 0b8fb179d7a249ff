#include "bench/ratio_reporter.hpp"

#include <cstdio>

namespace drift::bench {

void RatioReporter::ReportRuns(const std::vector<Run>& runs) {
  ConsoleReporter::ReportRuns(runs);
  for (const Run& r : runs) {
    if (r.run_type != Run::RT_Iteration || r.iterations == 0) continue;
    seconds_[r.benchmark_name()] = r.real_accumulated_time / static_cast<double>(r.iterations);
  }
}

void RatioReporter::Finalize() {
  std::printf("\n%-48s %12s %12s %8s\n", "ratio (ours / peer)", "ours", "peer", "ratio");
  for (const auto& [ours, peer_prefix] : pairs_) {
    for (const auto& [name, secs] : seconds_) {
      if (name.rfind(ours, 0) != 0) continue;
      const std::string peer = peer_prefix + name.substr(ours.size());
      const auto it = seconds_.find(peer);
      if (it == seconds_.end()) continue;
      std::printf("%-48s %10.3fms %10.3fms %8.3f\n", name.c_str(), secs * 1e3, it->second * 1e3, secs / it->second);
    }
  }
  ConsoleReporter::Finalize();
}

}  // namespace drift::bench
