#include "server/app/api_error.hpp"

#include <nlohmann/json.hpp>

namespace drift::app {

ApiError api_error_from(const EngineError& e) {
  int status = 500;
  switch (e.code()) {
    case ErrorCode::InvalidArgument:
    case ErrorCode::InvalidFormat:
      status = 400;
      break;
    case ErrorCode::NotFound:
      status = 404;
      break;
    case ErrorCode::TooLarge:
      status = 413;
      break;
    case ErrorCode::IoError:
      status = 500;
      break;
  }
  return ApiError(status, to_string(e.code()), e.what());
}

int http_status_of(SearchStatus s) {
  switch (s) {
    case SearchStatus::Found:
      return 200;
    case SearchStatus::StartOutsideMap:
    case SearchStatus::GoalOutsideMap:
    case SearchStatus::StartBlocked:
    case SearchStatus::GoalBlocked:
      return 400;
    case SearchStatus::NoPath:
    case SearchStatus::Cancelled:
    case SearchStatus::LimitReached:
      return 422;
  }
  return 500;
}

std::string error_body(const std::string& code, const std::string& message) {
  return nlohmann::json{{"error", {{"code", code}, {"message", message}}}}.dump(-1, ' ', false,
                                                                                nlohmann::json::error_handler_t::replace);
}

}  // namespace drift::app
