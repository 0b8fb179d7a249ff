#pragma once
// CliArgs: a subcommand's `--name value` options and `--flag` switches, parsed strictly:
// an option that is not declared, or declared but given twice, is an error.
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"

namespace drift::cli {

// A usage error: the message says which argument and why.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CliArgs {
 public:
  // valued: options taking a value; flags: switches without one. Throws UsageError.
  CliArgs(const std::vector<std::string>& args, const std::set<std::string>& valued,
          const std::set<std::string>& flags);

  bool has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
  std::optional<std::string> get(const std::string& name) const;
  std::string get_or(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name, double fallback) const;  // finite, else UsageError
  long long integer(const std::string& name, long long fallback) const;
  // An integer from lo to hi, else UsageError saying so.
  long long integer_in(const std::string& name, long long fallback, long long lo, long long hi) const;
  // "X,Y": two finite numbers.
  Point2 pair(const std::string& name) const;
  // "X,Y" or "X,Y,THETA" (theta 0 when left out).
  Pose2 pose(const std::string& name) const;
  // Finite numbers split at `separator`; empty when the option is absent.
  std::vector<double> numbers(const std::string& name, char separator) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace drift::cli
