#pragma once
// A console reporter that, after the usual table, prints each benchmark's time as a ratio
// to its peer: the benchmark named by replacing `ours_prefix` with `peer_prefix`.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

namespace drift::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter(std::string ours_prefix, std::string peer_prefix)
      : ours_(std::move(ours_prefix)), peer_(std::move(peer_prefix)) {}
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  std::string ours_, peer_;
  std::map<std::string, double> seconds_;  // benchmark name -> real time per iteration [s]
};

}  // namespace drift::bench
