#include "server/app/random_id.hpp"

#include <algorithm>
#include <cstdio>
#include <random>

namespace drift::app {

std::string random_hex_id() {
  static thread_local std::mt19937_64 random{std::random_device{}()};
  char id[17];
  std::snprintf(id, sizeof id, "%016llx", static_cast<unsigned long long>(random()));
  return id;
}

bool is_hex_id(std::string_view text) {
  return text.size() == 16 &&
         std::all_of(text.begin(), text.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

}  // namespace drift::app
