// An example dodgeball bot in C++: the external player protocol 1 (docs/PROTOCOL.md).
//
//   build/dodgeball --headless --player cmd:build/example_bot
//
// One JSON object per line on stdin, one answer per line on stdout (flushed). Its strategy: step
// off the line of a ball coming at it, keep 4..8 cells from the opponent while getting in line
// with it, throw when it is in line, by the player's facing rule (a ball goes the way the
// thrower faces).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

using Cell = std::pair<int, int>;
constexpr std::array<const char*, 4> kNames{"n", "e", "s", "w"};
constexpr std::array<Cell, 4> kSteps{{{0, -1}, {1, 0}, {0, 1}, {-1, 0}}};

int dirIndex(const std::string& s) {
    for (int i = 0; i < 4; ++i) {
        if (s == kNames[static_cast<std::size_t>(i)]) {
            return i;
        }
    }
    return -1;
}

Cell step(Cell p, int d) {
    const Cell s = kSteps[static_cast<std::size_t>(d)];
    return {p.first + s.first, p.second + s.second};
}

int manhattan(Cell a, Cell b) {
    return std::abs(a.first - b.first) + std::abs(a.second - b.second);
}

Cell cell(const nlohmann::json& j) {
    return {j[0].get<int>(), j[1].get<int>()};
}

class Bot {
public:
    explicit Bot(const nlohmann::json& hello)
        : width_(hello["arena"]["width"].get<int>()), height_(hello["arena"]["height"].get<int>()),
          rng_(hello["seed"].get<std::uint64_t>()) {
        for (const auto& p : hello["arena"]["obstacles"]) {
            blocked_.insert(cell(p));
        }
    }

    nlohmann::json tick(const nlohmann::json& obs) {
        const auto& me = obs["self"];
        const Cell pos = cell(me["pos"]);
        const Cell other = cell(obs["opponent"]["pos"]);
        std::vector<std::pair<Cell, int>> threats; // opponent balls: position, direction
        for (const auto& b : obs["balls"]) {
            if (b["owner"] == "opponent") {
                threats.emplace_back(cell(b["pos"]), dirIndex(b["dir"].get<std::string>()));
            }
        }
        auto threatened = [&](Cell p) {
            for (const auto& [at, dir] : threats) {
                const auto d = lineTo(at, p);
                if (d && *d == dir) {
                    return true;
                }
            }
            return false;
        };
        std::vector<int> options;
        for (int d = 0; d < 4; ++d) {
            const Cell q = step(pos, d);
            if (free(q) && q != other) {
                options.push_back(d);
            }
        }
        int move = -1;
        if (threatened(pos)) {
            std::vector<int> safe;
            for (int d : options) {
                if (!threatened(step(pos, d))) {
                    safe.push_back(d);
                }
            }
            if (!safe.empty()) {
                move = safe[pick(safe.size())];
            }
        } else if (!options.empty()) {
            const int dist = manhattan(pos, other);
            if (dist > 8 || dist < 4) {
                move = options[0];
                for (int d : options) {
                    const int nd = manhattan(step(pos, d), other);
                    const int best = manhattan(step(pos, move), other);
                    if (dist > 8 ? nd < best : nd > best) {
                        move = d;
                    }
                }
            } else {
                // Get in line (a clear one): shrink the smaller of the two offsets; ties and
                // sometimes any step at random.
                auto offset = [&](int d) {
                    const Cell q = step(pos, d);
                    if (lineTo(q, other)) {
                        return 0;
                    }
                    return std::max(1,
                                    std::min(std::abs(q.first - other.first),
                                             std::abs(q.second - other.second)));
                };
                int best = 1 << 20;
                for (int d : options) {
                    best = std::min(best, offset(d));
                }
                std::vector<int> ties;
                for (int d : options) {
                    if (offset(d) == best) {
                        ties.push_back(d);
                    }
                }
                move = ties[pick(ties.size())];
                if (pick(10) < 3) {
                    move = options[pick(options.size())];
                }
            }
        }
        nlohmann::json answer;
        answer["move"] = move < 0 ? "none" : kNames[static_cast<std::size_t>(move)];
        if (const auto aim = lineTo(pos, other); aim && me["cooldown"].get<int>() == 0) {
            const bool facing = dirIndex(me["facing"].get<std::string>()) == *aim;
            answer["move"] = facing ? "none" : kNames[static_cast<std::size_t>(*aim)];
            answer["throw"] = kNames[static_cast<std::size_t>(*aim)];
        }
        return answer;
    }

private:
    bool free(Cell p) const {
        return p.first >= 0 && p.second >= 0 && p.first < width_ && p.second < height_ &&
               blocked_.count(p) == 0;
    }
    /** The direction from a to b along a shared row or column with a clear path. */
    std::optional<int> lineTo(Cell a, Cell b) const {
        if (a == b || (a.first != b.first && a.second != b.second)) {
            return std::nullopt;
        }
        const int d =
            a.first == b.first ? (b.second > a.second ? 2 : 0) : (b.first > a.first ? 1 : 3);
        for (Cell p = step(a, d); p != b; p = step(p, d)) {
            if (!free(p)) {
                return std::nullopt;
            }
        }
        return d;
    }
    std::size_t pick(std::size_t n) { return static_cast<std::size_t>(rng_() % n); }

    int width_;
    int height_;
    std::set<Cell> blocked_;
    std::mt19937_64 rng_;
};

} // namespace

int main() {
    std::ios::sync_with_stdio(false);
    std::optional<Bot> bot;
    std::string line;
    while (std::getline(std::cin, line)) {
        const nlohmann::json msg = nlohmann::json::parse(line);
        const std::string type = msg.value("type", "");
        nlohmann::json answer;
        if (type == "hello") {
            bot.emplace(msg);
            answer = {{"protocol", 1}, {"name", "example-cpp"}};
        } else if (type == "reset") {
            continue; // no answer to a reset
        } else {
            answer = bot->tick(msg);
        }
        std::cout << answer.dump() << '\n' << std::flush;
    }
    return 0;
}
