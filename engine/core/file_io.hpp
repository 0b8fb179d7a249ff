#pragma once
// Whole-file reads with a size cap, and atomic writes (temporary file + rename or link), so a
// crash or a failed write never leaves a half-written file under the final name.
#include <cstdint>
#include <string>

namespace drift {

// Throws EngineError: NotFound when it cannot be opened, TooLarge above max_bytes.
std::string read_file(const std::string& path, std::uint64_t max_bytes);

// Writes bytes to path + ".tmp-<writer tag>-<random>" in the same folder, flushes, then
// renames over path. Throws EngineError(IoError) on failure and removes the temporary file.
void write_file_atomically(const std::string& path, const std::string& bytes);

// Creates path holding bytes, whole, only if no file has that name: false when one has.
// Whoever creates it first wins, across processes, and a crash never leaves it empty.
// Throws EngineError(IoError) on any other failure.
bool create_file_exclusively(const std::string& path, const std::string& bytes);

// Who writes a temporary file, as part of its name: "<host>~<pid>". A clean-up in a folder
// several processes share can then tell a dead writer's leftovers from a live one's work.
std::string writer_tag();
// The tag in a file name holding ".tmp-<tag>-" or starting "<tag>-"; empty when none.
std::string writer_in_name(const std::string& file_name);
// True when the tag's process is known to have ended: it ran on this host and no process
// has its pid now. A tag of another host is never known to be gone (only its age can tell).
bool writer_gone(const std::string& tag);

}  // namespace drift
