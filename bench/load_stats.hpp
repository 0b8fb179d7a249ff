#pragma once
// What the load and soak clients measure a server with: latency percentiles and the
// server process's resident memory.
#include <algorithm>
#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

namespace drift::bench {

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

// Resident memory of process pid [bytes], from /proc; 0 when it cannot be read.
inline std::size_t rss_of(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

}  // namespace drift::bench
