// dodgeball: entry point; everything lives in the app module.
#include "dodge/app/cli.hpp"

int main(int argc, char** argv) {
    return dodge::app::runCli(argc, argv);
}
