#include "server/app/api_error.hpp"

#include <new>

namespace drift::app {

ApiError current_api_error() {
  try {
    throw;
  } catch (const ApiError& e) {
    return e;
  } catch (const EngineError& e) {
    return api_error_from(e);
  } catch (const std::bad_alloc&) {
    return ApiError(503, "out_of_memory", "the server ran out of memory for this request");
  } catch (const std::exception& e) {
    return ApiError(500, "internal", std::string("internal error: ") + e.what());
  } catch (...) {
    return ApiError(500, "internal", "internal error");
  }
}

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

std::string search_status_message(const SearchResult& r, const SearchParams& p, const PlanningMapParams& map) {
  const std::string rule = "the robot's footprint does not fit there keeping its margin of " +
                           std::to_string(map.margin) + " m";
  switch (r.status) {
    case SearchStatus::StartOutsideMap: return "the start is outside the map";
    case SearchStatus::GoalOutsideMap: return "the goal is outside the map";
    case SearchStatus::StartBlocked:
      return "the start is blocked: " + rule;
    case SearchStatus::GoalBlocked:
      return "the goal is blocked: " + rule + " at any heading";
    case SearchStatus::NoPath: return "no path joins the start and the goal";
    case SearchStatus::Cancelled: return "the search was cancelled";
    case SearchStatus::LimitReached:
      return "the search reached its budget (" + std::to_string(p.max_expansions) + " expansions, " +
             std::to_string(static_cast<long long>(p.max_time_ms)) + " ms) before the goal";
    case SearchStatus::Found: break;
  }
  return "found";
}

}  // namespace drift::app
