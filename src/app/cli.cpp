// Placeholder CLI, replaced by the full command line.
#include "dodge/app/cli.hpp"

namespace dodge::app {
int runCli(int, char**) { return 0; }
} // namespace dodge::app
