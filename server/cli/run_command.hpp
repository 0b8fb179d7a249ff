#pragma once
// The one place a subcommand's errors become exit codes and messages: a usage error prints
// the message and the usage (exit 2), bad input or a failure prints a JSON error (exit 1).
#include <exception>
#include <ostream>
#include <string>

#include "engine/core/engine_error.hpp"
#include "server/cli/cli_args.hpp"
#include "server/codec/engine_json.hpp"

namespace drift::cli {

template <class Body>
int run_command(const char* name, const char* usage, std::ostream& err, Body body) {
  try {
    return body();
  } catch (const UsageError& e) {
    err << "drift " << name << ": " << e.what() << "\n" << usage;
    return 2;
  } catch (const EngineError& e) {
    err << codec::error_json(e) << "\n";
    return 1;
  } catch (const std::exception& e) {
    // Anything else (out of memory, a library's own exception) is still an error, not a crash.
    err << codec::error_json(EngineError(ErrorCode::IoError, std::string("internal error: ") + e.what())) << "\n";
    return 1;
  }
}

}  // namespace drift::cli
