#include "engine/core/engine_error.hpp"

namespace drift {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::InvalidFormat: return "invalid_format";
    case ErrorCode::NotFound: return "not_found";
    case ErrorCode::TooLarge: return "too_large";
    case ErrorCode::IoError: return "io_error";
  }
  return "unknown";
}

}  // namespace drift
