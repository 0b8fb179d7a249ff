#include "server/cli/cli_args.hpp"

#include <cmath>

#include "engine/core/number_text.hpp"

namespace drift::cli {

namespace {

double parse_double(const std::string& name, const std::string& text) {
  const auto v = parse_number(text);
  if (!v) throw UsageError("--" + name + ": '" + text + "' is not a finite number");
  return *v;
}

}  // namespace

CliArgs::CliArgs(const std::vector<std::string>& args, const std::set<std::string>& valued,
                 const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    // -o is short for --out wherever --out is an option.
    const std::string& a = args[i] == "-o" && valued.count("out") ? std::string("--out") : args[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (flags.count(name)) {
      if (inline_value) throw UsageError("--" + name + " takes no value");
      flags_.insert(name);
    } else if (valued.count(name)) {
      if (values_.count(name)) throw UsageError("--" + name + " given twice");
      if (inline_value) {
        values_[name] = *inline_value;
      } else {
        if (i + 1 >= args.size()) throw UsageError("--" + name + " needs a value");
        values_[name] = args[++i];
      }
    } else {
      throw UsageError("unknown option --" + name);
    }
  }
}

std::optional<std::string> CliArgs::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string CliArgs::get_or(const std::string& name, const std::string& fallback) const {
  return get(name).value_or(fallback);
}

double CliArgs::number(const std::string& name, double fallback) const {
  const auto v = get(name);
  return v ? parse_double(name, *v) : fallback;
}

long long CliArgs::integer(const std::string& name, long long fallback) const {
  const auto v = get(name);
  if (!v) return fallback;
  const std::optional<long long> n = parse_integer(*v);
  if (!n) throw UsageError("--" + name + ": '" + *v + "' is not an integer");
  return *n;
}

long long CliArgs::integer_in(const std::string& name, long long fallback, long long lo, long long hi) const {
  const long long v = integer(name, fallback);
  if (v < lo || v > hi) throw UsageError("--" + name + " must be " + std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}

std::vector<double> CliArgs::numbers(const std::string& name, char separator) const {
  const auto v = get(name);
  if (!v) return {};
  std::vector<double> out;
  std::size_t at = 0;
  while (true) {
    const auto end = v->find(separator, at);
    out.push_back(parse_double(name, v->substr(at, end == std::string::npos ? std::string::npos : end - at)));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return out;
}

Pose2 CliArgs::pose(const std::string& name) const {
  const std::vector<double> v = numbers(name, ',');
  if (v.size() != 2 && v.size() != 3) throw UsageError("--" + name + " must be X,Y or X,Y,THETA");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

Point2 CliArgs::pair(const std::string& name) const {
  const auto v = get(name);
  if (!v) throw UsageError("--" + name + " X,Y is required");
  const auto comma = v->find(',');
  if (comma == std::string::npos) throw UsageError("--" + name + " must be X,Y, got '" + *v + "'");
  return {parse_double(name, v->substr(0, comma)), parse_double(name, v->substr(comma + 1))};
}

}  // namespace drift::cli
