#include "engine/core/file_io.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
  // The size of the file opened, not of the path: another process may replace the file
  // (a write under a temporary name, renamed into place) between a look at the path and
  // the read, and a size from one file with the bytes of another is a torn read.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "'");
  const std::streamoff end = in.tellg();
  if (end < 0) throw EngineError(ErrorCode::IoError, "cannot read the size of '" + path + "'");
  const auto size = static_cast<std::uint64_t>(end);
  if (size > max_bytes) {
    throw EngineError(ErrorCode::TooLarge, "'" + path + "' is " + std::to_string(size) +
                                               " bytes, over the limit of " +
                                               std::to_string(max_bytes));
  }
  in.seekg(0);
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size) {
    throw EngineError(ErrorCode::IoError, "short read from '" + path + "'");
  }
  return bytes;
}

namespace {

// Writes bytes to a temporary file beside path ("<path>.tmp-<writer tag>-<random>", which a
// clean-up can tell from live work by its writer) and flushes it. Returns its name.
std::string write_temporary(const std::string& path, const std::string& bytes) {
  std::random_device rd;
  const std::string tmp = path + ".tmp-" + writer_tag() + "-" + std::to_string(rd());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw EngineError(ErrorCode::IoError, "cannot create '" + tmp + "'");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() &&
                  std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    throw EngineError(ErrorCode::IoError, "cannot write '" + tmp + "'");
  }
  return tmp;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = write_temporary(path, bytes);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw EngineError(ErrorCode::IoError, "cannot rename '" + tmp + "' to '" + path + "': " +
                                              ec.message());
  }
}

bool create_file_exclusively(const std::string& path, const std::string& bytes) {
  const std::string tmp = write_temporary(path, bytes);
  // link(2) makes the name with its bytes in one step and fails when the name exists; an
  // O_EXCL create and then a write would leave an empty file if the process died between.
  const int linked = ::link(tmp.c_str(), path.c_str());
  const int err = errno;
  std::remove(tmp.c_str());
  if (linked == 0) return true;
  if (err == EEXIST) return false;
  throw EngineError(ErrorCode::IoError, "cannot create '" + path + "': " + std::strerror(err));
}

namespace {

std::string host_name() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) return "unknown";
  std::string h(host);
  for (char& c : h) {
    if (c == '~' || c == '-' || c == '/' || c == '.') c = '_';  // the tag's separators stay unambiguous
  }
  return h.empty() ? "unknown" : h;
}

}  // namespace

std::string writer_tag() {
  static const std::string host = host_name();
  return host + "~" + std::to_string(::getpid());
}

std::string writer_in_name(const std::string& name) {
  std::size_t from = name.find(".tmp-");
  from = from == std::string::npos ? 0 : from + 5;
  const std::size_t tilde = name.find('~', from);
  if (tilde == std::string::npos) return "";
  const std::size_t end = name.find('-', tilde);
  if (end == std::string::npos || end == tilde + 1) return "";
  for (std::size_t i = tilde + 1; i < end; ++i) {
    if (name[i] < '0' || name[i] > '9') return "";
  }
  return name.substr(from, end - from);
}

bool writer_gone(const std::string& tag) {
  const std::size_t tilde = tag.find('~');
  if (tilde == std::string::npos || tag.substr(0, tilde) != host_name()) return false;
  const long pid = std::strtol(tag.c_str() + tilde + 1, nullptr, 10);
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace drift
