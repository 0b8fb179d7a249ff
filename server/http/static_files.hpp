#pragma once
// The static page: files under web/ with their MIME types and caching headers (an ETag from
// size and time; HTML is revalidated every time, the rest may be cached an hour). A path
// can never leave web/: dot segments, hidden files and links out are refused.
#include <filesystem>
#include <string>

#include "server/http/http_target.hpp"
#include "server/http/rest_api.hpp"

namespace drift::http {

ApiResponse serve_static(const std::filesystem::path& web_dir, const HttpTarget& target, const std::string& if_none_match);
std::string mime_type_of(const std::filesystem::path& file);

}  // namespace drift::http
