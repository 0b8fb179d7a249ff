#pragma once
// What every fuzz target shares: the errors a parser may throw for bad input (anything else
// escaping is a bug the fuzzer reports), and a private scratch folder for readers that take
// a path.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace drift::fuzz {

inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A folder of this process's own under the system's temporary folder.
const std::string& scratch_dir();
// Writes bytes to scratch_dir()/name and returns the path.
std::string scratch_file(const std::string& name, std::string_view bytes);

}  // namespace drift::fuzz
