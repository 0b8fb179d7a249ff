#pragma once
// Strict reading of JSON objects from outside: every field has a type and a range, unknown
// fields are refused, and every problem is an EngineError(InvalidArgument) whose message
// names the field by its path ("obstacles.moving[2].radius").
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"

namespace drift::codec {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string path);

  // Refuses any key not listed. Call once per object.
  void only(std::initializer_list<const char*> keys) const;
  bool has(const char* key) const;
  JsonReader child(const char* key) const;            // required
  double number(const char* key, double lo, double hi) const;  // required, finite, in range
  double number_or(const char* key, double fallback, double lo, double hi) const;
  long long integer(const char* key, long long lo, long long hi) const;
  long long integer_or(const char* key, long long fallback, long long lo, long long hi) const;
  bool boolean_or(const char* key, bool fallback) const;
  std::string string(const char* key, std::size_t max_length) const;
  std::string string_or(const char* key, const std::string& fallback, std::size_t max_length) const;
  Point2 point(const char* key) const;                // [x, y], finite, |v| <= 1e6
  std::vector<Point2> points(const char* key, std::size_t max_items) const;  // [[x, y], ...]

  // This value itself.
  Point2 as_point() const;
  const nlohmann::json& value() const { return value_; }
  const std::string& path() const { return path_; }
  std::size_t array_size(std::size_t max_items) const;  // this value must be an array
  JsonReader item(std::size_t i) const;

 private:
  [[noreturn]] void fail(const std::string& what) const;
  const nlohmann::json& field(const char* key) const;
  const nlohmann::json& value_;
  std::string path_;
};

}  // namespace drift::codec
