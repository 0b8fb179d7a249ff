#pragma once
// The one place a subcommand's errors become exit codes and messages: a usage error prints
// the message and the usage (exit 2), bad input or a failure prints a JSON error (exit 1),
// through the API's one exception boundary (app::current_api_error).
#include <exception>
#include <ostream>
#include <string>

#include "server/app/api_error.hpp"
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
  } catch (...) {
    // Bad input, or anything else (out of memory, a library's own exception): an error with
    // the code the API would give, not a crash.
    const app::ApiError e = app::current_api_error();
    err << codec::error_json(e.code(), e.what()) << "\n";
    return 1;
  }
}

}  // namespace drift::cli
