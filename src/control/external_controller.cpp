// The external player protocol (docs/PROTOCOL.md): hello, reset, one tick exchange per decide().
#include "dodge/control/external_controller.hpp"

#include "dodge/control/demonstrators.hpp"
#include "dodge/core/rng.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <iterator>
#include <nlohmann/json.hpp>

namespace dodge::control {

namespace {

constexpr std::string_view kPrefix = "cmd:";

const char* sideName(int side) {
    return side == core::kPlayer ? "player" : "npc";
}

const char* dirName(core::Dir d) {
    constexpr const char* names[] = {"n", "e", "s", "w", "none"};
    return names[static_cast<int>(d)];
}

std::optional<core::Dir> parseDir(std::string_view s) {
    for (int i = 0; i < 5; ++i) {
        const auto d = static_cast<core::Dir>(i);
        if (s == dirName(d)) {
            return d;
        }
    }
    return std::nullopt;
}

/** A line as shown in a message: at most 80 characters. */
std::string shown(std::string_view line) {
    if (line.size() <= 80) {
        return std::string(line);
    }
    return std::string(line.substr(0, 77)) + "...";
}

bool nameChar(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
}

} // namespace

bool isBotSpec(std::string_view spec) {
    return spec.substr(0, kPrefix.size()) == kPrefix;
}

std::optional<BotConfig> parseBotSpec(std::string_view spec) {
    if (!isBotSpec(spec)) {
        return std::nullopt;
    }
    std::string_view rest = spec.substr(kPrefix.size());
    BotConfig c;
    c.name = std::string(spec);
    const auto eq = rest.find('=');
    if (eq != std::string_view::npos && eq > 0 &&
        std::all_of(rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(eq), nameChar)) {
        c.name = std::string(rest.substr(0, eq));
        rest = rest.substr(eq + 1);
    }
    if (rest.find_first_not_of(" \t") == std::string_view::npos) {
        return std::nullopt;
    }
    c.command = std::string(rest);
    return c;
}

ExternalController::ExternalController(BotConfig config, std::uint64_t seed)
    : config_(std::move(config)), seed_(seed) {
    auto started = BotProcess::start(config_.command, config_.logPath);
    if (!started) {
        throw BotError(fmt::format("bot '{}': {}", config_.name, started.message()));
    }
    process_ = std::move(started).value();
    pid_ = process_->pid();
    process_->setSpin(BotProcess::spinOnThisMachine(config_.spinMicros));
    out_.reserve(1024);
    answer_.reserve(256);
}

void ExternalController::fail(std::int64_t tick, const std::string& what) {
    const std::string log = process_ ? process_->logPath() : config_.logPath;
    process_.reset(); // end it now: the error may be reported long before we are destroyed
    throw BotError(fmt::format("bot '{}' ({} side), tick {}: {} (its stderr is in {})",
                               config_.name,
                               side_ >= 0 ? sideName(side_) : "?",
                               tick,
                               what,
                               log),
                   tick,
                   what);
}

void ExternalController::failClosed(std::int64_t tick, const std::string& when) {
    fail(tick, fmt::format("it {} {}", process_->describeExit(0.2), when));
}

const std::string& ExternalController::exchange(const std::string& message,
                                                std::int64_t tick,
                                                const char* phase,
                                                double timeout) {
    if (!process_) {
        fail(tick, "the bot was already stopped by an earlier error");
    }
    const auto start = std::chrono::steady_clock::now();
    auto left = [&] {
        const double used =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return std::max(0.0, timeout - used);
    };
    const BotProcess::Status w = process_->writeLine(message, left());
    if (w == BotProcess::Status::Closed) {
        failClosed(tick, fmt::format("before reading the {}", phase));
    }
    if (w == BotProcess::Status::Timeout) {
        fail(tick, fmt::format("it did not read the {} within {:g} s", phase, timeout));
    }
    if (w != BotProcess::Status::Ok) {
        fail(tick, fmt::format("writing the {} failed: {}", phase, std::strerror(errno)));
    }
    std::string& line = answer_;
    const BotProcess::Status r = process_->readLine(line, left());
    if (r == BotProcess::Status::Closed) {
        failClosed(tick, fmt::format("before answering the {}", phase));
    }
    if (r == BotProcess::Status::Timeout) {
        fail(tick,
             fmt::format("no answer to the {} within {:g} s (--bot-timeout)", phase, timeout));
    }
    if (r == BotProcess::Status::TooLong) {
        fail(tick,
             fmt::format(
                 "its answer to the {} is longer than {} bytes", phase, BotProcess::kMaxLine));
    }
    if (r != BotProcess::Status::Ok) {
        fail(tick,
             fmt::format("reading its answer to the {} failed: {}", phase, std::strerror(errno)));
    }
    return line;
}

void ExternalController::hello(const core::World& world, int self) {
    side_ = self;
    const core::GameConfig& g = world.config;
    nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
    for (int y = 0; y < world.arena.height(); ++y) {
        for (int x = 0; x < world.arena.width(); ++x) {
            if (world.arena.obstacle({x, y})) {
                obstacles.push_back({x, y});
            }
        }
    }
    nlohmann::ordered_json j;
    j["protocol"] = kProtocolVersion;
    j["type"] = "hello";
    j["seed"] = seed_;
    j["side"] = sideName(self);
    j["arena"] = {{"width", world.arena.width()},
                  {"height", world.arena.height()},
                  {"obstacles", std::move(obstacles)}};
    j["rules"] = {{"ball_speed", g.ballSpeed},
                  {"cooldown", g.throwCooldown},
                  {"max_balls", g.maxBallsPerSide},
                  {"score_limit", g.scoreLimit},
                  {"time_limit", g.timeLimit}};
    // The hello also waits for the process to start (an interpreter on a busy machine).
    const std::string& line =
        exchange(j.dump(), world.tick, "hello", std::max(config_.timeout, kHelloTimeout));
    const auto a = nlohmann::json::parse(line, nullptr, false);
    if (a.is_discarded() || !a.is_object()) {
        fail(world.tick, "its answer to the hello is not a JSON object: '" + shown(line) + "'");
    }
    bool sawProtocol = false;
    for (const auto& [key, value] : a.items()) {
        if (key == "protocol") {
            if (!value.is_number_integer() || value.get<std::int64_t>() != kProtocolVersion) {
                fail(world.tick,
                     fmt::format("it speaks protocol {}, this game speaks {}",
                                 value.dump(),
                                 kProtocolVersion));
            }
            sawProtocol = true;
        } else if (key == "name") {
            if (!value.is_string()) {
                fail(world.tick, "'name' in its hello answer is not a string");
            }
            botName_ = value.get<std::string>();
        } else if (key == "ticks") {
            // The opt-in tick encoding (docs/PROTOCOL.md, "Compact ticks").
            if (value != "object" && value != "compact") {
                fail(world.tick,
                     fmt::format("'ticks' in its hello answer is {}, not \"object\" or "
                                 "\"compact\"",
                                 shown(value.dump())));
            }
            compact_ = value == "compact";
        } else {
            fail(world.tick,
                 "unknown field '" + key + "' in its hello answer (protocol, name, ticks)");
        }
    }
    if (!sawProtocol) {
        fail(world.tick, "its hello answer has no 'protocol'");
    }
}

void ExternalController::sendReset(const core::World& world) {
    match_ = world.match;
    out_.clear();
    fmt::format_to(std::back_inserter(out_),
                   R"({{"type":"reset","match":{},"tick":{}}})",
                   world.match,
                   world.tick);
    // No answer: the next tick message follows at once.
    if (process_->writeLine(out_, config_.timeout) != BotProcess::Status::Ok) {
        failClosed(world.tick, "before reading the reset");
    }
    prevTick_ = -1; // no events across a match start
}

const std::string& ExternalController::tickMessage(const core::World& world, int self) {
    // The last tick's events, from the difference between then and now (none across a match
    // start).
    const bool events = prevTick_ >= 0 && prevTick_ + 1 == world.tick;
    const auto s = static_cast<std::size_t>(self);
    const auto o = static_cast<std::size_t>(core::other(self));
    std::array<bool, 2> threw{};
    ended_.clear();
    if (events) {
        for (std::size_t i = 0; i < 2; ++i) {
            const int cd = world.chars[i].cooldown;
            threw[i] = world.config.throwCooldown > 1 && prevCooldown_[i] == 0 &&
                       cd == world.config.throwCooldown - 1;
        }
        for (const core::Ball& b : world.balls) {
            if (b.id >= prevNextBallId_) {
                threw[static_cast<std::size_t>(b.owner)] = true;
            }
        }
        auto live = [&](int id) {
            return std::any_of(world.balls.begin(), world.balls.end(), [id](const core::Ball& b) {
                return b.id == id;
            });
        };
        for (int id : prevBalls_) {
            if (!live(id)) {
                ended_.push_back(id);
            }
        }
        for (int id = prevNextBallId_; id < world.nextBallId; ++id) {
            if (!live(id)) {
                ended_.push_back(id); // thrown and ended within the tick
            }
        }
    }
    out_.clear();
    auto it = std::back_inserter(out_);
    if (compact_) {
        // docs/PROTOCOL.md, "Compact ticks": one array of integers, in the object's order.
        fmt::format_to(it, FMT_COMPILE("[{},{},{}"), world.tick, world.match, world.matchTick);
        for (const std::size_t who : {s, o}) {
            const core::Character& c = world.chars[who];
            fmt::format_to(it,
                           FMT_COMPILE(",{},{},{},{},{},{}"),
                           c.pos.x,
                           c.pos.y,
                           static_cast<int>(c.facing),
                           c.cooldown,
                           c.score,
                           c.hit ? 1 : 0);
        }
        out_ += ",[";
        bool first = true;
        for (const core::Ball& b : world.balls) {
            fmt::format_to(it,
                           FMT_COMPILE("{}{},{},{},{},{}"),
                           first ? "" : ",",
                           b.id,
                           b.pos.x,
                           b.pos.y,
                           static_cast<int>(b.dir),
                           b.owner == self ? 1 : 0);
            first = false;
        }
        out_ += "],[";
        if (events) {
            fmt::format_to(it,
                           FMT_COMPILE("{},{},{},{}"),
                           world.chars[s].hit ? 1 : 0,
                           world.chars[o].hit ? 1 : 0,
                           threw[s] ? 1 : 0,
                           threw[o] ? 1 : 0);
            for (const int id : ended_) {
                fmt::format_to(it, FMT_COMPILE(",{}"), id);
            }
        }
        out_ += "]]";
        return out_;
    }
    fmt::format_to(it,
                   FMT_COMPILE(R"({{"type":"tick","tick":{},"match":{},"match_tick":{})"),
                   world.tick,
                   world.match,
                   world.matchTick);
    auto character = [&](const char* key, std::size_t who) {
        const core::Character& c = world.chars[who];
        fmt::format_to(
            it,
            FMT_COMPILE(
                R"(,"{}":{{"pos":[{},{}],"facing":"{}","cooldown":{},"score":{},"hit":{}}})"),
            key,
            c.pos.x,
            c.pos.y,
            dirName(c.facing),
            c.cooldown,
            c.score,
            c.hit);
    };
    character("self", s);
    character("opponent", o);
    out_ += R"(,"balls":[)";
    bool first = true;
    for (const core::Ball& b : world.balls) {
        fmt::format_to(it,
                       FMT_COMPILE(R"({}{{"id":{},"pos":[{},{}],"dir":"{}","owner":"{}"}})"),
                       first ? "" : ",",
                       b.id,
                       b.pos.x,
                       b.pos.y,
                       dirName(b.dir),
                       b.owner == self ? "self" : "opponent");
        first = false;
    }
    out_ += R"(],"events":{)";
    if (events) {
        fmt::format_to(
            it,
            FMT_COMPILE(
                R"("hit":{{"self":{},"opponent":{}}},"threw":{{"self":{},"opponent":{}}},)"),
            world.chars[s].hit,
            world.chars[o].hit,
            threw[s],
            threw[o]);
        out_ += R"("ended":[)";
        first = true;
        for (const int id : ended_) {
            fmt::format_to(it, FMT_COMPILE("{}{}"), first ? "" : ",", id);
            first = false;
        }
        out_ += "]";
    }
    out_ += "}}";
    return out_;
}

core::Command ExternalController::parseAnswer(const std::string& line, std::int64_t tick) {
    // A bot says the same few lines over and over: each line that parsed is remembered with its
    // command (parsing is a function of the line alone), so most ticks parse nothing.
    if (const auto known = known_.find(line); known != known_.end()) {
        return known->second;
    }
    const auto a = nlohmann::json::parse(line, nullptr, false);
    if (a.is_discarded()) {
        fail(tick, "malformed JSON in its answer: '" + shown(line) + "'");
    }
    if (!a.is_object()) {
        fail(tick, "its answer is not a JSON object: '" + shown(line) + "'");
    }
    core::Command c;
    bool sawMove = false;
    for (const auto& [key, value] : a.items()) {
        const bool isMove = key == "move";
        if (!isMove && key != "throw") {
            fail(tick, "unknown field '" + key + "' in its answer (move, throw)");
        }
        if (!isMove && value.is_null()) {
            continue;
        }
        const std::optional<core::Dir> d =
            value.is_string() ? parseDir(value.get_ref<const std::string&>()) : std::nullopt;
        if (!d) {
            fail(tick,
                 fmt::format("'{}' is {}, not a {} (\"n\", \"e\", \"s\", \"w\" or \"none\")",
                             key,
                             shown(value.dump()),
                             isMove ? "move" : "throw direction"));
        }
        (isMove ? c.move : c.throwDir) = *d;
        sawMove = sawMove || isMove;
    }
    if (!sawMove) {
        fail(tick, "its answer has no 'move': '" + shown(line) + "'");
    }
    if (line.size() <= kKnownLineMax && known_.size() < kKnownMax) {
        known_.emplace(line, c);
    }
    return c;
}

void ExternalController::remember(const core::World& world) {
    prevTick_ = world.tick;
    prevNextBallId_ = world.nextBallId;
    prevBalls_.clear();
    for (const core::Ball& b : world.balls) {
        prevBalls_.push_back(b.id);
    }
    for (std::size_t i = 0; i < 2; ++i) {
        prevCooldown_[i] = world.chars[i].cooldown;
    }
}

core::Command ExternalController::decide(const core::World& world, int self) {
    if (side_ < 0) {
        hello(world, self);
    }
    if (world.match != match_) {
        sendReset(world);
    }
    const std::string& line =
        exchange(tickMessage(world, self), world.tick, "tick message", config_.timeout);
    const core::Command c = parseAnswer(line, world.tick);
    remember(world);
    return c;
}

std::unique_ptr<Controller>
makePlayer(std::string_view spec, std::uint64_t seed, double timeout, const std::string& logPath) {
    if (auto bot = parseBotSpec(spec)) {
        bot->timeout = timeout;
        bot->logPath = logPath;
        return std::make_unique<ExternalController>(std::move(*bot), seed);
    }
    if (isBotSpec(spec)) {
        throw BotError(fmt::format("'{}': no command after cmd:", spec));
    }
    return makeDemonstrator(spec, seed);
}

} // namespace dodge::control
