#include "server/codec/json_reader.hpp"

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift::codec {

using nlohmann::json;

JsonReader::JsonReader(const json& value, std::string path) : value_(value), path_(std::move(path)) {}

void JsonReader::fail(const std::string& what) const {
  throw EngineError(ErrorCode::InvalidArgument, (path_.empty() ? std::string("body") : path_) + ": " + what);
}

void JsonReader::only(std::initializer_list<const char*> keys) const {
  if (!value_.is_object()) fail("must be an object");
  for (const auto& [k, v] : value_.items()) {
    bool known = false;
    for (const char* key : keys) known = known || k == key;
    if (!known) fail("unknown field '" + k.substr(0, 64) + "'");
  }
}

bool JsonReader::has(const char* key) const { return value_.is_object() && value_.contains(key); }

const json& JsonReader::field(const char* key) const {
  if (!value_.is_object()) fail("must be an object");
  const auto it = value_.find(key);
  if (it == value_.end()) fail(std::string("missing field '") + key + "'");
  return *it;
}

JsonReader JsonReader::child(const char* key) const {
  const json& v = field(key);
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (!v.is_object() && !v.is_array()) throw EngineError(ErrorCode::InvalidArgument, p + ": must be an object or a list");
  return JsonReader(v, p);
}

double JsonReader::number(const char* key, double lo, double hi) const {
  const json& v = field(key);
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (!v.is_number()) throw EngineError(ErrorCode::InvalidArgument, p + ": must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi) {
    throw EngineError(ErrorCode::InvalidArgument, p + ": must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  }
  return d;
}

double JsonReader::number_or(const char* key, double fallback, double lo, double hi) const {
  return has(key) ? number(key, lo, hi) : fallback;
}

long long JsonReader::integer(const char* key, long long lo, long long hi) const {
  const json& v = field(key);
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (!v.is_number_integer()) throw EngineError(ErrorCode::InvalidArgument, p + ": must be an integer");
  const bool too_big = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi);
  const long long i = too_big ? hi : v.get<long long>();
  if (too_big || i < lo || i > hi) {
    throw EngineError(ErrorCode::InvalidArgument, p + ": must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  }
  return i;
}

long long JsonReader::integer_or(const char* key, long long fallback, long long lo, long long hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool JsonReader::boolean_or(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const json& v = field(key);
  if (!v.is_boolean()) fail(std::string(key) + " must be true or false");
  return v.get<bool>();
}

std::string JsonReader::string(const char* key, std::size_t max_length) const {
  const json& v = field(key);
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (!v.is_string()) throw EngineError(ErrorCode::InvalidArgument, p + ": must be a string");
  const std::string s = v.get<std::string>();
  if (s.size() > max_length) throw EngineError(ErrorCode::InvalidArgument, p + ": longer than " + std::to_string(max_length));
  return s;
}

std::string JsonReader::string_or(const char* key, const std::string& fallback, std::size_t max_length) const {
  return has(key) ? string(key, max_length) : fallback;
}

Point2 JsonReader::point(const char* key) const {
  const json& v = field(key);
  return JsonReader(v, path_.empty() ? key : path_ + "." + key).as_point();
}

std::vector<Point2> JsonReader::points(const char* key, std::size_t max_items) const {
  const JsonReader list = child(key);
  const std::size_t n = list.array_size(max_items);
  std::vector<Point2> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(list.item(i).as_point());
  return out;
}

Point2 JsonReader::as_point() const {
  if (!value_.is_array() || value_.size() != 2 || !value_[0].is_number() || !value_[1].is_number()) {
    fail("must be [x, y], two numbers");
  }
  const Point2 p{value_[0].get<double>(), value_[1].get<double>()};
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6) {
    fail("coordinates must be finite and within 1e6 m");
  }
  return p;
}

std::size_t JsonReader::array_size(std::size_t max_items) const {
  if (!value_.is_array()) fail("must be a list");
  if (value_.size() > max_items) fail("more than " + std::to_string(max_items) + " items");
  return value_.size();
}

JsonReader JsonReader::item(std::size_t i) const { return JsonReader(value_.at(i), path_ + "[" + std::to_string(i) + "]"); }

}  // namespace drift::codec
