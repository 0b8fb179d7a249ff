#pragma once
// The request target ("/api/v1/maps/demo?format=binary") split into a decoded path and
// query parameters. Strict: a bad percent escape, a control or NUL byte, a path that does
// not start with '/', or a repeated parameter is an ApiError(400). Query values alone may
// hold tabs and line breaks.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace drift::http {

struct HttpTarget {
  std::string path;                          // percent-decoded
  std::vector<std::string> segments;         // path split on '/', empty ones dropped
  std::map<std::string, std::string> query;  // decoded; '+' is a space

  std::optional<std::string> param(const std::string& key) const;
};

HttpTarget parse_target(std::string_view target, std::size_t max_length = 4096);

}  // namespace drift::http
