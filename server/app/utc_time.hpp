#pragma once
// Timestamps as the API and the request log write them: ISO 8601, UTC, to the second.
#include <ctime>
#include <string>

namespace drift::app {

std::string iso_utc(std::time_t t);  // "2026-12-16T05:30:00Z"

}  // namespace drift::app
