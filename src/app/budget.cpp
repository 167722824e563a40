// The resource budget's flags and estimates (see include/dodge/app/budget.hpp).
#include "dodge/app/budget.hpp"

#include "dodge/agent/ego_encoder.hpp"
#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"

#include <charconv>
#include <fmt/format.h>

namespace dodge::app {

std::string formatBytes(std::uint64_t bytes) {
    constexpr const char* kUnits[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    if (bytes < 1024) {
        return fmt::format("{} bytes", bytes);
    }
    double v = static_cast<double>(bytes);
    int u = -1;
    while (v >= 1024.0 && u < 5) {
        v /= 1024.0;
        ++u;
    }
    return fmt::format("{:.3g} {}", v, kUnits[u]);
}

std::optional<std::uint64_t> parseByteSize(const std::string& text) {
    std::uint64_t v = 0;
    const char* b = text.data();
    const char* e = text.data() + text.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc{} || r.ptr == b) {
        return std::nullopt;
    }
    std::string unit(r.ptr, e);
    for (char& c : unit) {
        c = c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
    }
    int shift = 0;
    if (unit.empty() || unit == "B") {
        shift = 0;
    } else if (unit == "K" || unit == "KB" || unit == "KIB") {
        shift = 10;
    } else if (unit == "M" || unit == "MB" || unit == "MIB") {
        shift = 20;
    } else if (unit == "G" || unit == "GB" || unit == "GIB") {
        shift = 30;
    } else if (unit == "T" || unit == "TB" || unit == "TIB") {
        shift = 40;
    } else {
        return std::nullopt;
    }
    if (v > (std::uint64_t{1} << (60 - shift))) {
        return std::nullopt;
    }
    return v << shift;
}

void addMemoryFlag(CLI::App& app) {
    app.add_option_function<std::string>(
           "--max-memory",
           [](const std::string& s) { core::budget().memoryBytes = *parseByteSize(s); },
           "Memory budget for what the inputs may cost, e.g. 2G, 512M (default 2G); larger "
           "configurations, files and pipes are refused before they are allocated")
        ->check(CLI::Validator(
            [](std::string& s) -> std::string {
                const auto v = parseByteSize(s);
                if (!v || *v < (std::uint64_t{1} << 20)) {
                    return "expected a size of at least 1M such as 512M, 2G or 8G, got '" + s + "'";
                }
                return {};
            },
            "SIZE"));
}

void addWorkFlag(CLI::App& app) {
    app.add_option_function<std::uint64_t>(
           "--max-work",
           [](std::uint64_t v) { core::budget().work = v; },
           "Work budget of a solve: sweeps x (state-action pairs + counts) it may take (default "
           "3e9, about a minute)")
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 60));
}

std::uint64_t learnerStates(const agent::AgentConfig& a) {
    const auto g = static_cast<std::uint64_t>(a.zones);
    std::uint64_t states = 2 * g * g * g * g;
    if (a.state == agent::StateKind::Ego) {
        states += static_cast<std::uint64_t>(agent::EgoEncoder(a.egoOpponent).numStates());
    }
    return states;
}

std::uint64_t learnerBytes(const agent::AgentConfig& a) {
    return learnerStates(a) * core::kBytesPerLearnerState;
}

core::Status checkLearnerBudget(const agent::AgentConfig& a) {
    const std::uint64_t need = learnerBytes(a);
    const std::uint64_t limit = core::budget().memoryBytes;
    if (need <= limit) {
        return {};
    }
    return core::Status::fail(
        fmt::format("--zones {} with --state {}: {} states need about {}, over the memory "
                    "budget of {}; use fewer zones, or raise the budget with --max-memory",
                    a.zones,
                    agent::stateKindName(a.state),
                    learnerStates(a),
                    formatBytes(need),
                    formatBytes(limit)));
}

std::uint64_t inputByteLimit(std::uint64_t bytesPerInputByte) {
    return core::budget().memoryBytes / (bytesPerInputByte == 0 ? 1 : bytesPerInputByte);
}

} // namespace dodge::app
