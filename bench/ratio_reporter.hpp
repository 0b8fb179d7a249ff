#pragma once
// A console reporter that, after the usual table, prints each benchmark's time as a ratio
// to its peer: the benchmark named by replacing `ours_prefix` with `peer_prefix`.
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace drift::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter(std::string ours_prefix, std::string peer_prefix)
      : pairs_{{std::move(ours_prefix), std::move(peer_prefix)}} {}
  // Several (ours, peer) prefix pairs, one ratio table.
  explicit RatioReporter(std::vector<std::pair<std::string, std::string>> pairs) : pairs_(std::move(pairs)) {}
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  std::vector<std::pair<std::string, std::string>> pairs_;
  std::map<std::string, double> seconds_;  // benchmark name -> real time per iteration [s]
};

}  // namespace drift::bench
