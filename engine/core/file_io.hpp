#pragma once
// Whole-file reads with a size cap, and atomic writes (temporary file + rename), so a crash
// or a failed write never leaves a half-written file under the final name.
#include <cstdint>
#include <string>

namespace drift {

// Throws EngineError: NotFound when it cannot be opened, TooLarge above max_bytes.
std::string read_file(const std::string& path, std::uint64_t max_bytes);

// Writes bytes to path + ".tmp-<random>" in the same folder, flushes, then renames over path.
// Throws EngineError(IoError) on failure and removes the temporary file.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace drift
