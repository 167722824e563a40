// An example dodgeball bot in C++: the external player protocol 1 (docs/PROTOCOL.md).
//
//   build/dodgeball --headless --player cmd:build/example_bot
//
// One JSON object per line on stdin, one answer per line on stdout (flushed). Its strategy: step
// off the line of a ball coming at it, keep 4..8 cells from the opponent while getting in line
// with it, throw when it is in line, by the player's facing rule (a ball goes the way the
// thrower faces).
//
// Fast enough not to be the bottleneck at tens of thousands of ticks per second: the tick
// messages are read with nlohmann-json's SAX interface (only the fields it uses, no DOM), the
// obstacles are a grid, and an answer is one write.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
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

/** What the bot uses of a message: its type and, for a tick, the two positions, its facing and
 *  cooldown, and the opponent's balls. */
struct Observation {
    std::string type;
    Cell pos{};
    Cell other{};
    int facing = -1;
    int cooldown = 0;
    std::vector<std::pair<Cell, int>> threats; // opponent balls: position, direction
};

/**
 * Fills an Observation from a message's SAX events (nlohmann::json::sax_parse): it remembers the
 * key at each depth (1: "self", "balls"...; 2: "pos", "cooldown"...) and the index in an array.
 */
class ObservationReader final : public nlohmann::json_sax<nlohmann::json> {
public:
    explicit ObservationReader(Observation& obs) : obs_(obs) {
        obs_.type.clear();
        obs_.threats.clear();
    }
    bool null() override { return true; }
    bool boolean(bool /*value*/) override { return true; }
    bool number_integer(number_integer_t v) override { return number(v); }
    bool number_unsigned(number_unsigned_t v) override {
        return number(static_cast<number_integer_t>(v));
    }
    bool number_float(number_float_t /*value*/, const string_t& /*text*/) override { return true; }
    bool binary(binary_t& /*value*/) override { return true; }
    bool string(string_t& s) override {
        if (depth_ == 1 && key_[1] == "type") {
            obs_.type = s;
        } else if (depth_ == 2 && key_[1] == "self" && key_[2] == "facing") {
            obs_.facing = dirIndex(s);
        } else if (depth_ == 2 && key_[1] == "balls") {
            if (key_[2] == "dir") {
                ballDir_ = dirIndex(s);
            } else if (key_[2] == "owner") {
                ballIsOpponent_ = s == "opponent";
            }
        }
        return true;
    }
    bool start_object(std::size_t /*elements*/) override {
        ++depth_;
        if (depth_ < kDepth) {
            key_[static_cast<std::size_t>(depth_)].clear();
        }
        if (depth_ == 2 && key_[1] == "balls") {
            ballDir_ = -1;
            ballIsOpponent_ = false;
        }
        return true;
    }
    bool key(string_t& k) override {
        if (depth_ < kDepth) {
            key_[static_cast<std::size_t>(depth_)] = k;
        }
        return true;
    }
    bool end_object() override {
        if (depth_ == 2 && key_[1] == "balls" && ballIsOpponent_) {
            obs_.threats.emplace_back(ballPos_, ballDir_);
        }
        --depth_;
        return true;
    }
    bool start_array(std::size_t /*elements*/) override {
        index_ = 0;
        return true;
    }
    bool end_array() override { return true; }
    bool parse_error(std::size_t position,
                     const std::string& /*token*/,
                     const nlohmann::detail::exception& e) override {
        std::cerr << "example_bot: bad JSON at byte " << position << ": " << e.what() << '\n';
        return false;
    }

private:
    static constexpr int kDepth = 4;
    bool number(number_integer_t v) {
        if (depth_ != 2) {
            return true;
        }
        if (key_[1] == "self" && key_[2] == "cooldown") {
            obs_.cooldown = static_cast<int>(v);
            return true;
        }
        if (key_[2] != "pos") {
            return true;
        }
        Cell* c = key_[1] == "self"       ? &obs_.pos
                  : key_[1] == "opponent" ? &obs_.other
                  : key_[1] == "balls"    ? &ballPos_
                                          : nullptr;
        if (c != nullptr) {
            (index_ == 0 ? c->first : c->second) = static_cast<int>(v);
        }
        ++index_;
        return true;
    }

    Observation& obs_;
    int depth_ = 0;
    std::array<std::string, kDepth> key_;
    int index_ = 0;
    Cell ballPos_{};
    int ballDir_ = -1;
    bool ballIsOpponent_ = false;
};

class Bot {
public:
    explicit Bot(const nlohmann::json& hello)
        : width_(hello["arena"]["width"].get<int>()), height_(hello["arena"]["height"].get<int>()),
          blocked_(static_cast<std::size_t>(width_ * height_), 0),
          rng_(hello["seed"].get<std::uint64_t>()) {
        for (const auto& p : hello["arena"]["obstacles"]) {
            const Cell c = cell(p);
            if (inside(c)) {
                blocked_[index(c)] = 1;
            }
        }
    }

    /** The answer to a tick (one JSON line, without its newline). */
    std::string tick(const Observation& obs) {
        const Cell pos = obs.pos;
        const Cell other = obs.other;
        const auto& threats = obs.threats;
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
        int throwDir = -1;
        if (const auto aim = lineTo(pos, other); aim && obs.cooldown == 0) {
            move = obs.facing == *aim ? -1 : *aim; // face it this tick, or stand if already
            throwDir = *aim;
        }
        std::string answer = R"({"move":")";
        answer += move < 0 ? "none" : kNames[static_cast<std::size_t>(move)];
        if (throwDir >= 0) {
            answer += R"(","throw":")";
            answer += kNames[static_cast<std::size_t>(throwDir)];
        }
        answer += "\"}";
        return answer;
    }

private:
    bool inside(Cell p) const {
        return p.first >= 0 && p.second >= 0 && p.first < width_ && p.second < height_;
    }
    std::size_t index(Cell p) const {
        return static_cast<std::size_t>(p.second * width_ + p.first);
    }
    bool free(Cell p) const { return inside(p) && blocked_[index(p)] == 0; }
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
    std::vector<char> blocked_; ///< per cell, row by row: 1 = obstacle
    std::mt19937_64 rng_;
};

} // namespace

int main() {
    std::ios::sync_with_stdio(false);
    std::optional<Bot> bot;
    std::string line;
    std::string answer;
    Observation obs;
    while (std::getline(std::cin, line)) {
        ObservationReader reader(obs);
        if (!nlohmann::json::sax_parse(line, &reader)) {
            return 1;
        }
        if (obs.type == "hello") {
            bot.emplace(nlohmann::json::parse(line)); // once: the arena, the obstacles, the seed
            answer = R"({"protocol":1,"name":"example-cpp"})";
        } else if (obs.type == "reset") {
            continue; // no answer to a reset
        } else if (!bot) {
            std::cerr << "example_bot: a tick before the hello\n";
            return 1;
        } else {
            answer = bot->tick(obs);
        }
        answer += '\n';
        std::cout.write(answer.data(), static_cast<std::streamsize>(answer.size()));
        std::cout.flush(); // one write per answer
    }
    return 0;
}
