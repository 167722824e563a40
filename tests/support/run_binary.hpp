/** @file The real dodgeball binary (DODGE_BINARY) run with arguments: its exit code and stderr. */
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace dodge::test {

struct BinaryRun {
    int code = -1;   ///< the exit status, -1 when it did not exit normally
    std::string err; ///< what it wrote to stderr (stdout is discarded, stdin is /dev/null)
};

/** `dodgeball ARGS` through the shell (so ARGS may quote); `tag` names the scratch file. */
inline BinaryRun runBinary(const std::string& args, const std::string& tag = "run") {
    const auto err = std::filesystem::temp_directory_path() /
                     ("dodge_" + tag + "_" + std::to_string(::getpid()) + ".txt");
    const std::string cmd = std::string("'") + DODGE_BINARY + "' " + args + " >/dev/null 2>'" +
                            err.string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    BinaryRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    std::ostringstream text;
    text << in.rdbuf();
    r.err = text.str();
    std::filesystem::remove(err);
    return r;
}

} // namespace dodge::test
