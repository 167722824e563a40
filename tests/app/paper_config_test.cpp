/** @file The paper's configuration (--state paper --no-fallback --alpha 1: argmax policy, the
 *  zone level over one-tick moves) is untouched by the movement work: a short experiment is
 *  byte-identical to the one the tree before it wrote (tests/data/experiment/paper_pure.csv,
 *  made by that tree's binary with the same command). */
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {
std::string readAll(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
} // namespace

TEST_CASE("the paper's configuration: a short experiment is byte-identical to before the "
          "movement work") {
    const auto dir = std::filesystem::temp_directory_path() / "dodge_paper_config_test";
    std::filesystem::remove_all(dir);
    // The command that made the golden file (docs/EXPERIMENTS.md, "Learning movement"); the
    // difficulty is given because its default became 0.03 for the shared throwing rules.
    const std::string cmd =
        std::string(DODGE_BINARY) +
        " experiment -q --state paper --no-fallback --alpha 1 --mistakes 0 --seeds 2 "
        "--train-ticks 3000 --eval-ticks 2000 --demonstrator sidestepper,kiter "
        "--conditions fsm,mdp,mdp-fsm,hybrid --jobs 1 -o " +
        dir.string() + " > /dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    const std::string golden =
        readAll(std::filesystem::path(DODGE_TEST_DATA) / "experiment" / "paper_pure.csv");
    REQUIRE(!golden.empty());
    CHECK(readAll(dir / "results.csv") == golden);
    std::filesystem::remove_all(dir);
}
