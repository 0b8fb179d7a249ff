#include "server/http/static_files.hpp"

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "server/app/api_error.hpp"

namespace drift::http {

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kMaxStaticBytes = 32ull << 20;

[[noreturn]] void not_found(const std::string& path) {
  throw app::ApiError(404, "not_found", "no file " + path.substr(0, 200));
}

}  // namespace

std::string mime_type_of(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  if (ext == ".woff2") return "font/woff2";
  return "application/octet-stream";
}

ApiResponse serve_static(const fs::path& web_dir, const HttpTarget& target, const std::string& if_none_match) {
  fs::path rel;
  for (const std::string& seg : target.segments) {
    if (seg.front() == '.' || seg.find('\\') != std::string::npos || seg.find('\0') != std::string::npos) {
      not_found(target.path);
    }
    rel /= seg;
  }
  std::error_code ec;
  const fs::path root = fs::canonical(web_dir, ec);
  if (ec) not_found(target.path);
  fs::path file = root / rel;
  if (fs::is_directory(file, ec)) file /= "index.html";
  const fs::path real = fs::canonical(file, ec);
  if (ec || !fs::is_regular_file(real, ec)) not_found(target.path);
  // A link inside web/ must not lead out of it.
  const auto [r, f] = std::mismatch(root.begin(), root.end(), real.begin(), real.end());
  if (r != root.end()) not_found(target.path);
  const auto size = fs::file_size(real, ec);
  const auto time = fs::last_write_time(real, ec).time_since_epoch().count();
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a chain of string '+'.
  std::string etag = "\"";
  etag.append(std::to_string(size)).append("-").append(std::to_string(time)).append("\"");
  ApiResponse out;
  out.content_type = mime_type_of(real);
  out.headers.emplace_back("ETag", etag);
  out.headers.emplace_back("Cache-Control", real.extension() == ".html" ? "no-cache" : "public, max-age=3600");
  out.headers.emplace_back("X-Content-Type-Options", "nosniff");
  if (if_none_match == etag) {
    out.status = 304;
    return out;
  }
  out.body = read_file(real.string(), kMaxStaticBytes);
  return out;
}

}  // namespace drift::http
