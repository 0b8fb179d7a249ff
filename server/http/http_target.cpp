#include "server/http/http_target.hpp"

#include "server/app/api_error.hpp"

namespace drift::http {

namespace {

[[noreturn]] void bad(const std::string& why) { throw app::ApiError(400, "invalid_argument", "request target: " + why); }

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Query values may hold line breaks and tabs (a YAML text); paths and names may not.
std::string decode(std::string_view s, bool query_value) {
  const bool plus_is_space = query_value;
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '%') {
      if (i + 2 >= s.size()) bad("truncated percent escape");
      const int hi = hex(s[i + 1]), lo = hex(s[i + 2]);
      if (hi < 0 || lo < 0) bad("bad percent escape");
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    } else if (c == '+' && plus_is_space) {
      c = ' ';
    }
    const bool whitespace = c == '\n' || c == '\r' || c == '\t';
    if ((static_cast<unsigned char>(c) < 0x20 && !(query_value && whitespace)) || c == 0x7f) {
      bad("control characters are not allowed");
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::optional<std::string> HttpTarget::param(const std::string& key) const {
  const auto it = query.find(key);
  if (it == query.end()) return std::nullopt;
  return it->second;
}

HttpTarget parse_target(std::string_view target, std::size_t max_length) {
  if (target.size() > max_length) bad("longer than " + std::to_string(max_length) + " bytes");
  if (target.empty() || target.front() != '/') bad("must start with '/'");
  HttpTarget t;
  const auto q = target.find('?');
  t.path = decode(target.substr(0, q), false);
  std::size_t at = 0;
  while (at <= t.path.size()) {
    const auto slash = t.path.find('/', at);
    const std::string seg = t.path.substr(at, slash == std::string::npos ? std::string::npos : slash - at);
    if (!seg.empty()) t.segments.push_back(seg);
    if (slash == std::string::npos) break;
    at = slash + 1;
  }
  if (q != std::string_view::npos) {
    std::string_view rest = target.substr(q + 1);
    while (!rest.empty()) {
      const auto amp = rest.find('&');
      const std::string_view pair = rest.substr(0, amp);
      if (!pair.empty()) {
        const auto eq = pair.find('=');
        const std::string key = decode(pair.substr(0, eq), false);
        const std::string value = eq == std::string_view::npos ? "" : decode(pair.substr(eq + 1), true);
        if (key.empty()) bad("empty query parameter name");
        if (!t.query.emplace(key, value).second) bad("query parameter '" + key.substr(0, 64) + "' given twice");
      }
      if (amp == std::string_view::npos) break;
      rest = rest.substr(amp + 1);
    }
  }
  return t;
}

}  // namespace drift::http
