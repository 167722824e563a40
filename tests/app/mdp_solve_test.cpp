/** @file `mdp solve`: output format, trace, flag overrides and errors on a small hand-made file. */
#include "dodge/app/mdp_solve.hpp"

#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using dodge::app::MdpSolveOptions;
using dodge::app::runMdpSolve;

namespace {

/** A file in the temp folder, removed on destruction. */
class TempFile {
public:
    TempFile(const std::string& name, const std::string& text)
        : path_(std::filesystem::temp_directory_path() /
                ("dodge_mdp_solve_test_" + std::to_string(::getpid()) + "_" + name)) {
        std::ofstream(path_) << text;
    }
    ~TempFile() { std::filesystem::remove(path_); }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
    std::string path() const { return path_.string(); }

private:
    std::filesystem::path path_;
};

// State 0 absorbs with reward 0. State 1: action 0 pays 1 and goes to 0, action 1 goes to 2.
// State 2: action 0 pays 4 and goes to 0, action 1 stays. At gamma 0.5: V = (0, 2, 4), exact
// after two sweeps, so the third has residual 0.
const char* const kChain = R"(dodgeball-mdp 1
states 3
actions 2
gamma 0.5
count 0 0 0 1
count 0 1 0 1
count 1 0 0 2
count 1 1 2 2
count 2 0 0 1
count 2 1 2 1
reward 1 0 1
reward 2 0 4
)";

/** The fields of the last line, which must read "# sweeps N residual R bound B time_ms T converged
 * C". */
std::vector<std::string> summaryFields(const std::string& text) {
    REQUIRE(text.size() > 1);
    REQUIRE(text.back() == '\n');
    const std::size_t start = text.rfind('\n', text.size() - 2) + 1;
    std::istringstream line(text.substr(start));
    std::vector<std::string> fields;
    for (std::string f; line >> f;) {
        fields.push_back(f);
    }
    REQUIRE(fields.size() == 11);
    CHECK(fields[0] == "#");
    CHECK(fields[1] == "sweeps");
    CHECK(fields[3] == "residual");
    CHECK(fields[5] == "bound");
    CHECK(fields[7] == "time_ms");
    CHECK(fields[9] == "converged");
    return fields;
}

} // namespace

TEST_CASE("runMdpSolve prints values, policy and a summary") {
    const TempFile file("chain.mdp", kChain);
    MdpSolveOptions options;
    options.file = file.path();
    std::ostringstream out, err;
    REQUIRE(runMdpSolve(options, out, err) == 0);
    CHECK(err.str().empty());
    const std::string text = out.str();
    CHECK(text.rfind("0 0 0\n1 2 1\n2 4 0\n# sweeps 3 residual 0 bound 2e-06 time_ms ", 0) == 0);
    const std::vector<std::string> f = summaryFields(text);
    CHECK(f[2] == "3");
    CHECK(f[4] == "0");
    CHECK(f[6] == "2e-06");
    const std::size_t dot = f[8].find('.');
    REQUIRE(dot != std::string::npos);
    CHECK(f[8].size() == dot + 4); // milliseconds with three decimals
    CHECK(std::stod(f[8]) >= 0.0);
    CHECK(f[10] == "yes");
}

TEST_CASE("runMdpSolve --trace prints one line per sweep first") {
    const TempFile file("trace.mdp", kChain);
    MdpSolveOptions options;
    options.file = file.path();
    options.trace = true;
    std::ostringstream out, err;
    REQUIRE(runMdpSolve(options, out, err) == 0);
    CHECK(
        out.str().rfind("# sweep 1 residual 4\n# sweep 2 residual 1\n# sweep 3 residual 0\n0 0 0\n"
                        "1 2 1\n2 4 0\n# sweeps 3 ",
                        0) == 0);
}

TEST_CASE("runMdpSolve flags override the file, gamma 1 has an infinite bound") {
    const TempFile file("gamma1.mdp", kChain);
    MdpSolveOptions options;
    options.file = file.path();
    options.gamma = 1.0;
    std::ostringstream out, err;
    REQUIRE(runMdpSolve(options, out, err) == 0);
    // At gamma 1 state 1 waits for state 2's 4 as well.
    CHECK(out.str().find("1 4 1\n") != std::string::npos);
    CHECK(out.str().find(" bound inf ") != std::string::npos);

    options.gamma.reset();
    options.maxSweeps = 1;
    std::ostringstream out2;
    REQUIRE(runMdpSolve(options, out2, err) == 0);
    CHECK(out2.str().find("# sweeps 1 residual 4 bound 2e-06 ") != std::string::npos);
    CHECK(out2.str().find("converged no\n") != std::string::npos);
}

TEST_CASE("runMdpSolve rejects a malformed file with its line, exit 2") {
    const TempFile file("bad.mdp", "dodgeball-mdp 1\nstates 3\nactions 2\ncount 0 5 0 1\n");
    MdpSolveOptions options;
    options.file = file.path();
    std::ostringstream out, err;
    CHECK(runMdpSolve(options, out, err) == 2);
    CHECK(out.str().empty());
    CHECK(err.str() == "dodgeball mdp solve: " + file.path() +
                           ": line 4: count: action 5 out of range [0, 2)\n");
}

TEST_CASE("runMdpSolve reports an unreadable file with the OS reason, exit 2") {
    MdpSolveOptions options;
    options.file = "/nonexistent/dodge/model.mdp";
    std::ostringstream out, err;
    CHECK(runMdpSolve(options, out, err) == 2);
    CHECK(err.str() ==
          "dodgeball mdp solve: /nonexistent/dodge/model.mdp: No such file or directory\n");
}

TEST_CASE("runMdpSolve rejects an out-of-range flag, exit 2") {
    const TempFile file("flag.mdp", kChain);
    MdpSolveOptions options;
    options.file = file.path();
    options.gamma = 1.5;
    std::ostringstream out, err;
    CHECK(runMdpSolve(options, out, err) == 2);
    CHECK(err.str() == "dodgeball mdp solve: --gamma 1.5 out of range (0, 1]\n");
}

TEST_CASE(
    "runMdpSolve refuses values that overflow to inf or NaN, exit 2, instead of 'converged'") {
    // Reward 1e308 at gamma 0.95: V overflows to inf by sweep 2 and inf - inf is NaN; the NaN
    // residual once compared as small and the output said "converged yes".
    const TempFile file("overflow.mdp",
                        "dodgeball-mdp 1\nstates 2\nactions 1\nreward 0 0 1e308\n"
                        "count 0 0 0 1\ncount 1 0 1 1\n");
    MdpSolveOptions options;
    options.file = file.path();
    std::ostringstream out, err;
    CHECK(runMdpSolve(options, out, err) == 2);
    CHECK(out.str().empty());
    CHECK(err.str().find("overflowed to inf or NaN") != std::string::npos);
    // Large but finite (V tends to 1e300 / 0.05): solved, just not converged in 100 sweeps.
    const TempFile big("big.mdp",
                       "dodgeball-mdp 1\nstates 2\nactions 1\nreward 0 0 1e300\n"
                       "count 0 0 0 1\ncount 1 0 1 1\n");
    options.file = big.path();
    options.maxSweeps = 100;
    std::ostringstream out2, err2;
    CHECK(runMdpSolve(options, out2, err2) == 0);
    CHECK(summaryFields(out2.str())[10] == "no");
}
