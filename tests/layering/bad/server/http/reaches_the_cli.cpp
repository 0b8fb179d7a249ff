// Breaks: HTTP includes the command line.
#include "server/cli/commands.hpp"
