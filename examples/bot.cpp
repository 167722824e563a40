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
// obstacles are a grid, nothing is allocated per tick, and an answer is one write(2). With
// `--spin US` (and more than one CPU) it waits for the next message by non-blocking reads for
// up to US microseconds before it sleeps in poll(2); off by default (docs/PROTOCOL.md, "Speed").
//
// It asks for compact tick messages (docs/PROTOCOL.md, "Compact ticks"): a fifth of the bytes,
// and parsing them is most of what a bot does per tick; `--object` keeps the JSON objects.
// Arguments other than `--spin US` and `--object` are ignored.
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <poll.h>
#include <random>
#include <sched.h>
#include <string>
#include <string_view>
#include <sys/stat.h>
#include <unistd.h>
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

/** Up to four directions, without allocating. */
struct Dirs {
    std::array<int, 4> d{};
    std::size_t n = 0;
    void push_back(int v) { d[n++] = v; }
    bool empty() const { return n == 0; }
    std::size_t size() const { return n; }
    int operator[](std::size_t i) const { return d[i]; }
    const int* begin() const { return d.data(); }
    const int* end() const { return d.data() + n; }
};

/**
 * Fills an Observation from a compact tick (docs/PROTOCOL.md, "Compact ticks"): one array of
 * integers, [tick, match, match_tick, self x, y, facing, cooldown, score, hit, opponent (the
 * same six), [balls: id, x, y, dir, mine...], [events]].
 */
class CompactReader final : public nlohmann::json_sax<nlohmann::json> {
public:
    explicit CompactReader(Observation& obs) : obs_(obs) {
        obs_.type = "tick";
        obs_.threats.clear();
    }
    bool null() override { return false; }
    bool boolean(bool /*value*/) override { return false; }
    bool number_integer(number_integer_t v) override { return number(v); }
    bool number_unsigned(number_unsigned_t v) override {
        return number(static_cast<number_integer_t>(v));
    }
    bool number_float(number_float_t /*value*/, const string_t& /*text*/) override { return false; }
    bool binary(binary_t& /*value*/) override { return false; }
    bool string(string_t& /*value*/) override { return false; }
    bool start_object(std::size_t /*elements*/) override { return false; }
    bool key(string_t& /*key*/) override { return false; }
    bool end_object() override { return false; }
    bool start_array(std::size_t /*elements*/) override {
        ++depth_;
        inner_ = 0;
        return true;
    }
    bool end_array() override {
        if (--depth_ == 1) {
            ++index_; // the balls or the events array was one element of the outer one
        }
        return true;
    }
    bool parse_error(std::size_t position,
                     const std::string& /*token*/,
                     const nlohmann::detail::exception& e) override {
        std::cerr << "example_bot: bad compact tick at byte " << position << ": " << e.what()
                  << '\n';
        return false;
    }

private:
    bool number(number_integer_t n) {
        const int v = static_cast<int>(n);
        if (depth_ == 1) {
            switch (index_++) {
            case 3:
                obs_.pos.first = v;
                break;
            case 4:
                obs_.pos.second = v;
                break;
            case 5:
                obs_.facing = v < 4 ? v : -1;
                break;
            case 6:
                obs_.cooldown = v;
                break;
            case 9:
                obs_.other.first = v;
                break;
            case 10:
                obs_.other.second = v;
                break;
            default:
                break;
            }
        } else if (depth_ == 2 && index_ == 15) { // a ball: id, x, y, dir, mine
            ball_[static_cast<std::size_t>(inner_ % 5)] = v;
            if (inner_ % 5 == 4 && v == 0) {
                obs_.threats.emplace_back(Cell{ball_[1], ball_[2]}, ball_[3] < 4 ? ball_[3] : -1);
            }
            ++inner_;
        }
        return true;
    }

    Observation& obs_;
    int depth_ = 0;
    int index_ = 0; ///< the element of the outer array
    int inner_ = 0; ///< the element of the current inner array
    std::array<int, 5> ball_{};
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

    /** The answer to a tick (one JSON line and its newline) into `answer`. */
    void tick(const Observation& obs, std::string& answer) {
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
        Dirs options;
        for (int d = 0; d < 4; ++d) {
            const Cell q = step(pos, d);
            if (free(q) && q != other) {
                options.push_back(d);
            }
        }
        int move = -1;
        if (threatened(pos)) {
            Dirs safe;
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
                Dirs ties;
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
        answer = R"({"move":")";
        answer += move < 0 ? "none" : kNames[static_cast<std::size_t>(move)];
        if (throwDir >= 0) {
            answer += R"(","throw":")";
            answer += kNames[static_cast<std::size_t>(throwDir)];
        }
        answer += "\"}\n";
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

/**
 * Lines from a file descriptor, read into one reused buffer. With a spin, a read first tries
 * non-blocking reads for that long before it sleeps in poll().
 */
class LineReader {
public:
    LineReader(int fd, int spinMicros) : fd_(fd), spin_(spinMicros) {
        struct stat st {};
        // Only a pipe is made non-blocking: a terminal's flags are shared with the shell.
        if (spin_ > 0 && fstat(fd_, &st) == 0 && S_ISFIFO(st.st_mode)) {
            fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
        } else {
            spin_ = 0;
        }
        buffer_.resize(1 << 16);
    }
    /** The next line without its newline; false at the end of input. Valid until the next call. */
    bool next(std::string_view& line) {
        for (;;) {
            if (const void* nl = std::memchr(buffer_.data() + begin_, '\n', end_ - begin_)) {
                const std::size_t at = static_cast<const char*>(nl) - buffer_.data();
                line = std::string_view(buffer_.data() + begin_, at - begin_);
                begin_ = at + 1;
                return true;
            }
            if (begin_ > 0) { // keep the partial line at the front
                std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
                end_ -= begin_;
                begin_ = 0;
            }
            if (end_ == buffer_.size()) {
                buffer_.resize(buffer_.size() * 2);
            }
            const ssize_t n = fill();
            if (n <= 0) {
                return false;
            }
            end_ += static_cast<std::size_t>(n);
        }
    }

private:
    ssize_t fill() {
        char* to = buffer_.data() + end_;
        const std::size_t room = buffer_.size() - end_;
        if (spin_ > 0 && shouldSpin()) {
            // A long gap between two reads: descheduled while spinning, the game most likely ran
            // on this CPU (where a spin only delays it). That spin counts as a miss.
            auto last = std::chrono::steady_clock::now();
            const auto until = last + std::chrono::microseconds(spin_);
            bool descheduled = false;
            for (;;) {
                const ssize_t n = ::read(fd_, to, room);
                if (n >= 0 || (errno != EAGAIN && errno != EINTR)) {
                    record(!descheduled);
                    return n;
                }
                const auto now = std::chrono::steady_clock::now();
                descheduled = descheduled || now - last > std::chrono::microseconds(15);
                last = now;
                if (now >= until) {
                    break;
                }
            }
            record(false);
        }
        if (spin_ == 0) { // a blocking descriptor: one read(2) per message, no poll
            for (;;) {
                const ssize_t n = ::read(fd_, to, room);
                if (n >= 0 || errno != EINTR) {
                    return n;
                }
            }
        }
        for (;;) {
            pollfd pfd{fd_, POLLIN, 0};
            if (poll(&pfd, 1, -1) < 0 && errno != EINTR) {
                return -1;
            }
            const ssize_t n = ::read(fd_, to, room);
            if (n >= 0 || (errno != EAGAIN && errno != EINTR)) {
                return n;
            }
        }
    }

    // Spin only while spins find the message (as the game's dodge::control::SpinPolicy): in
    // probes of 8 reads; two misses in a probe pause the spin for 16 reads, doubling up to
    // 4096 while probes keep failing (the game is slow, or shares this CPU).
    bool shouldSpin() {
        if (pause_ > 0) {
            --pause_;
            return false;
        }
        return true;
    }
    void record(bool hit) {
        ++probeReads_;
        probeMisses_ += hit ? 0 : 1;
        if (probeMisses_ >= 2) {
            pauseLength_ = std::clamp(pauseLength_ * 2, 16, 4096);
            pause_ = pauseLength_;
            probeReads_ = probeMisses_ = 0;
        } else if (probeReads_ >= 8) {
            pauseLength_ = 0;
            probeReads_ = probeMisses_ = 0;
        }
    }

    int fd_;
    int spin_;
    int probeReads_ = 0;
    int probeMisses_ = 0;
    int pause_ = 0;
    int pauseLength_ = 0;
    std::vector<char> buffer_;
    std::size_t begin_ = 0;
    std::size_t end_ = 0;
};

bool writeAll(std::string_view s) {
    while (!s.empty()) {
        const ssize_t n = ::write(1, s.data(), s.size());
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            return false;
        }
        s.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

/** `--spin US`: US when this process may run on more than one CPU, else 0; 0 without it. */
int spinMicros(int argc, char** argv) {
    int spin = 0;
    for (int i = 1; i + 1 < argc; ++i) {
        if (std::string_view(argv[i]) == "--spin") {
            spin = std::max(0, std::atoi(argv[i + 1]));
        }
    }
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    return sched_getaffinity(0, sizeof cpus, &cpus) == 0 && CPU_COUNT(&cpus) > 1 ? spin : 0;
}

} // namespace

bool hasArg(int argc, char** argv, std::string_view arg) {
    for (int i = 1; i < argc; ++i) {
        if (arg == argv[i]) {
            return true;
        }
    }
    return false;
}

int main(int argc, char** argv) {
    // Compact ticks unless `--object` (the same games: only the encoding differs).
    const bool compact = !hasArg(argc, argv, "--object");
    std::optional<Bot> bot;
    LineReader in(0, spinMicros(argc, argv));
    std::string_view line;
    std::string answer;
    answer.reserve(64);
    Observation obs;
    while (in.next(line)) {
        bool ok = false;
        if (!line.empty() && line.front() == '[') { // a compact tick
            CompactReader reader(obs);
            ok = nlohmann::json::sax_parse(line.begin(), line.end(), &reader);
        } else {
            ObservationReader reader(obs);
            ok = nlohmann::json::sax_parse(line.begin(), line.end(), &reader);
        }
        if (!ok) {
            return 1;
        }
        if (obs.type == "hello") {
            bot.emplace(nlohmann::json::parse(line)); // once: the arena, the obstacles, the seed
            answer = compact ? R"({"protocol":1,"name":"example-cpp","ticks":"compact"})"
                             : R"({"protocol":1,"name":"example-cpp"})";
            answer += '\n';
        } else if (obs.type == "reset") {
            continue; // no answer to a reset
        } else if (!bot) {
            std::cerr << "example_bot: a tick before the hello\n";
            return 1;
        } else {
            bot->tick(obs, answer);
        }
        if (!writeAll(answer)) { // one write per answer
            return 1;
        }
    }
    return 0;
}
