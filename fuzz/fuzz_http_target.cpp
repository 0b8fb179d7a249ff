// The HTTP request target: path and query parsing, and the map ids taken from it.
#include "fuzz/fuzz_support.hpp"
#include "server/app/api_error.hpp"
#include "server/app/map_store.hpp"
#include "server/http/http_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const drift::http::HttpTarget t = drift::http::parse_target(drift::fuzz::text_of(data, size));
    for (const std::string& s : t.segments) (void)drift::app::valid_map_id(s);
    if (const auto name = t.param("name")) (void)drift::app::valid_map_id(*name);
  } catch (const drift::app::ApiError&) {
  }
  return 0;
}
