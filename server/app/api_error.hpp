#pragma once
// ApiError: a request's failure as the HTTP API reports it: a status, a stable code and a
// message, sent as {"error": {"code", "message"}}. The one table from engine errors and
// search statuses to HTTP statuses lives here.
#include <stdexcept>
#include <string>

#include "engine/core/engine_error.hpp"
#include "engine/global/astar.hpp"
#include "engine/global/planning_map.hpp"

namespace drift::app {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message)
      : std::runtime_error(message), status_(status), code_(std::move(code)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }

 private:
  int status_;
  std::string code_;
};

// The one exception boundary: the exception being handled, as the API reports it: an
// ApiError as it is, an EngineError by the table below, out of memory as 503
// out_of_memory, anything else 500 internal. Call it only inside a catch block; REST, the
// sockets, jobs and the CLI all do.
ApiError current_api_error();

// invalid_argument / invalid_format -> 400, not_found -> 404, too_large -> 413, io_error -> 500.
ApiError api_error_from(const EngineError& e);
// Found -> 200; a start or goal outside the map or blocked -> 400; no path, cancelled or a
// budget reached -> 422. The code is the status's name.
int http_status_of(SearchStatus s);

// What a search status means, in words, for the error message.
std::string search_status_message(const SearchResult& r, const SearchParams& p, const PlanningMapParams& map);

}  // namespace drift::app
