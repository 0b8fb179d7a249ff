#pragma once
// The one exception the engine throws for bad input; outcomes (no path, cancelled, ...)
// are statuses in results, never exceptions.
#include <stdexcept>
#include <string>

namespace drift {

enum class ErrorCode {
  InvalidArgument,  // a parameter out of range, NaN, inconsistent sizes
  InvalidFormat,    // a file that does not parse
  NotFound,         // a file that does not exist or cannot be opened
  TooLarge,         // over a configured size limit
  IoError,          // reading or writing failed midway
};

const char* to_string(ErrorCode code);

class EngineError : public std::runtime_error {
 public:
  EngineError(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

// Throws EngineError(InvalidArgument, what) unless ok.
inline void require_argument(bool ok, const std::string& what) {
  if (!ok) throw EngineError(ErrorCode::InvalidArgument, what);
}

}  // namespace drift
