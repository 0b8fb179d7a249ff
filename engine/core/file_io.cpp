#include "engine/core/file_io.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/core/engine_error.hpp"

namespace drift {

std::string read_file(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "': no such file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw EngineError(ErrorCode::NotFound, "cannot read the size of '" + path + "'");
  if (size > max_bytes) {
    throw EngineError(ErrorCode::TooLarge, "'" + path + "' is " + std::to_string(size) +
                                               " bytes, over the limit of " +
                                               std::to_string(max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "'");
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size) {
    throw EngineError(ErrorCode::IoError, "short read from '" + path + "'");
  }
  return bytes;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  std::random_device rd;
  const std::string tmp = path + ".tmp-" + std::to_string(rd());
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) throw EngineError(ErrorCode::IoError, "cannot create '" + tmp + "'");
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() &&
                    std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
      std::remove(tmp.c_str());
      throw EngineError(ErrorCode::IoError, "cannot write '" + tmp + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw EngineError(ErrorCode::IoError, "cannot rename '" + tmp + "' to '" + path + "': " +
                                              ec.message());
  }
}

}  // namespace drift
