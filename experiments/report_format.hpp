#pragma once
// Number formatting shared by the report's Markdown and its claim checks.
#include <string>

#include "experiments/report_summary.hpp"

namespace drift::experiments {

std::string fixed(double value, int digits);
std::string mean_sd(const Spread& s, int digits);  // "12.3 ± 4.5"
std::string ratio(double numerator, double denominator);  // "x0.42", or "n/a"

}  // namespace drift::experiments
