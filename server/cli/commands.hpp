#pragma once
// The `drift` subcommands. Each takes the arguments after its name, prints its result on
// out and problems on err, and returns the process exit code:
// 0 success, 1 bad input or failure, 2 usage error, 3 a plan ran but found no path.
#include <iosfwd>
#include <string>
#include <vector>

namespace drift::cli {

int run_plan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_generate(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_import(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_serve(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_experiments(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_simulate(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace drift::cli
