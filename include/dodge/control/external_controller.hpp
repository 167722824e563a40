/** A player driven by an external process over the JSON-lines protocol of docs/PROTOCOL.md. */
#pragma once

#include "dodge/control/bot_process.hpp"
#include "dodge/control/controller.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace dodge::control {

/** The protocol version this game speaks (the "protocol" of the hello). */
inline constexpr int kProtocolVersion = 1;

/** Seconds the hello may take at least (the bot's start-up), whatever the tick timeout. */
inline constexpr double kHelloTimeout = 10.0;

/** A bad bot: what went wrong, naming the bot, its side and the tick. */
class BotError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
    BotError(const std::string& message, std::int64_t tick, std::string detail)
        : std::runtime_error(message), tick_(tick), detail_(std::move(detail)) {}
    /** The tick it happened on (-1 when the bot could not even start). */
    std::int64_t tick() const { return tick_; }
    /** What was wrong, without the bot's name and log (for a short status line). */
    const std::string& detail() const { return detail_; }

private:
    std::int64_t tick_ = -1;
    std::string detail_;
};

/** How to run one bot. */
struct BotConfig {
    std::string command;                       ///< given to /bin/sh -c
    std::string name;                          ///< shown in messages and experiment tables
    double timeout = 1.0;                      ///< seconds per exchange (hello, each tick)
    std::string logPath = "dodgeball-bot.log"; ///< the bot's stderr is appended here
    /** Microseconds each read of an answer spins before it sleeps (BotProcess::setSpin), only
     *  with more than one CPU; 0 (the default): none. Off by default: on the shared 2-CPU VM it
     *  was slower under load (docs/PROTOCOL.md, "Speed"). Transport only: same messages. */
    int spinMicros = 0;
};

/** True for a "cmd:..." player spec. */
bool isBotSpec(std::string_view spec);
/**
 * "cmd:COMMAND" or "cmd:NAME=COMMAND" (NAME: letters, digits, '_', '-', '.'). The name defaults
 * to the whole spec. nullopt when `spec` is not a cmd: spec or the command is empty.
 */
std::optional<BotConfig> parseBotSpec(std::string_view spec);

/**
 * Starts the process at construction (throws BotError when it cannot); speaks the hello on the
 * first decide(), a reset at each match start, and one tick exchange per decide(). Any protocol
 * violation throws BotError; the process group is ended when the controller goes.
 */
class ExternalController final : public Controller {
public:
    ExternalController(BotConfig config, std::uint64_t seed);
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return config_.name; }
    void reset() override {}
    /** True when the bot asked for compact tick messages in its hello answer. */
    bool compactTicks() const { return compact_; }
    /** The name the bot gave in its hello answer ("" if none). */
    const std::string& botName() const { return botName_; }
    const BotConfig& config() const { return config_; }
    /** The bot process's id (it stays known after the process was ended). */
    pid_t pid() const { return pid_; }
    /** The bot's process while it runs (nullptr after an error). */
    const BotProcess* process() const { return process_.get(); }

private:
    [[noreturn]] void fail(std::int64_t tick, const std::string& what);
    [[noreturn]] void failClosed(std::int64_t tick, const std::string& when);
    /** Sends `message`, returns the answer line (in a buffer reused by the next exchange). */
    const std::string&
    exchange(const std::string& message, std::int64_t tick, const char* phase, double timeout);
    void hello(const core::World& world, int self);
    void sendReset(const core::World& world);
    const std::string& tickMessage(const core::World& world, int self);
    core::Command parseAnswer(const std::string& line, std::int64_t tick);
    void remember(const core::World& world);

    BotConfig config_;
    std::uint64_t seed_;
    std::unique_ptr<BotProcess> process_;
    pid_t pid_ = -1;
    std::string botName_;
    int side_ = -1;
    int match_ = 0; ///< the match the last reset announced (0 = none yet)
    // The world as of the last decide(), to report the last tick's events.
    std::int64_t prevTick_ = -1;
    int prevNextBallId_ = 0;
    std::vector<int> prevBalls_;
    std::array<int, 2> prevCooldown_{};
    std::string out_;        ///< message buffer, reused
    std::string answer_;     ///< answer buffer, reused
    std::vector<int> ended_; ///< the balls whose flight ended in the last tick, reused
    bool compact_ = false;   ///< the bot asked for compact ticks in its hello answer
    /** Answers that parsed, and their commands: at most kKnownMax lines of <= kKnownLineMax. */
    std::unordered_map<std::string, core::Command> known_;
    static constexpr std::size_t kKnownMax = 256;
    static constexpr std::size_t kKnownLineMax = 128;
};

/**
 * A controller for a player spec: a built-in demonstrator name (makeDemonstrator) or a cmd:
 * spec (ExternalController with `timeout` and `logPath`). nullptr for an unknown name; throws
 * BotError when a bot cannot be started.
 */
std::unique_ptr<Controller>
makePlayer(std::string_view spec, std::uint64_t seed, double timeout, const std::string& logPath);

} // namespace dodge::control
