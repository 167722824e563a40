// `dodgeball replay FILE` in the terminal.
#include "dodge/app/replay.hpp"

#include <iostream>

namespace dodge::app {

int runReplayInteractive(const ReplayOptions&) {
    std::cerr << "dodgeball: replay: the terminal form is not built yet; use --headless\n";
    return 2;
}

} // namespace dodge::app
