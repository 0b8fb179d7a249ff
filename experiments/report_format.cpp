#include "experiments/report_format.hpp"

#include <cmath>
#include <cstdio>

namespace drift::experiments {

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string mean_sd(const Spread& s, int digits) {
  if (s.n == 0) return "n/a";
  return fixed(s.mean, digits) + " ± " + fixed(s.sd, digits);
}

std::string ratio(double numerator, double denominator) {
  if (denominator == 0.0) return "n/a";
  std::string out = "x";  // appended, not "x" + ...: GCC 12 warns falsely (-Wrestrict, PR 105651)
  out += fixed(numerator / denominator, 2);
  return out;
}

}  // namespace drift::experiments
