// drift: the one binary; each subcommand lives in its own file.
#include <iostream>
#include <string>
#include <vector>

#include "engine/core/memory_policy.hpp"
#include "server/cli/commands.hpp"

namespace {

constexpr const char* kUsage =
    "usage: drift <command> [options]\n"
    "commands:\n"
    "  serve      the HTTP + WebSocket server with the browser page (the main job)\n"
    "  plan       plan a route on a map file, or run a Moving AI scenario file\n"
    "  generate   write a synthetic underground roadway map, or its point cloud\n"
    "  import     turn a point cloud (PCD/PLY) into a roadway map\n"
    "  simulate   drive the robot along a planned route with the DWA, with obstacles\n"
    "  experiments  the paper's experiments on the bundled maps, as a report\n"
    "Run 'drift <command> --help' for its options.\n";

}  // namespace

int main(int argc, char** argv) {
  drift::keep_freed_memory_for_reuse();
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "serve") return drift::cli::run_serve(args, std::cout, std::cerr);
  if (command == "plan") return drift::cli::run_plan(args, std::cout, std::cerr);
  if (command == "generate") return drift::cli::run_generate(args, std::cout, std::cerr);
  if (command == "import") return drift::cli::run_import(args, std::cout, std::cerr);
  if (command == "experiments") return drift::cli::run_experiments(args, std::cout, std::cerr);
  if (command == "simulate") return drift::cli::run_simulate(args, std::cout, std::cerr);
  if (command == "--help" || command == "help") {
    std::cout << kUsage;
    return 0;
  }
  std::cerr << "drift: unknown command '" << command << "'\n" << kUsage;
  return 2;
}
