/** The game state and its pure, deterministic tick rule. No I/O, no terminal. */
#pragma once

#include "dodge/core/arena.hpp"
#include "dodge/core/command.hpp"
#include "dodge/core/geometry.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/core/rng.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace dodge::core {

/** Index of a character: the human's side and the NPC's side. Controllers take a `self`. */
inline constexpr int kPlayer = 0;
inline constexpr int kNpc = 1;
constexpr int other(int self) {
    return 1 - self;
}

/** Rules and layout. Everything a replay needs besides the commands. */
struct GameConfig {
    int width = 25; ///< interior cells, walls excluded
    int height = 15;
    int obstacles = 6; ///< obstacle blocks placed from the seed (0 = open arena)
    std::uint64_t seed = 1;
    int ballSpeed = 2;       ///< cells per tick (a character walks 1)
    int throwCooldown = 8;   ///< ticks between two throws of one character
    int maxBallsPerSide = 3; ///< live balls one character may have in flight (<= kMaxBallsPerSide)
    int scoreLimit = 10;     ///< a match ends when one side reaches it (0 = no limit)
    int timeLimit = 1800;    ///< ticks per match (0 = no limit); 1800 = 3 minutes at 10 tps
    friend bool operator==(const GameConfig&, const GameConfig&) = default;
};

struct Character {
    Vec2 pos;
    Dir facing = Dir::E;
    int cooldown = 0; ///< ticks until the next throw is allowed
    int score = 0;    ///< hits scored in this match
    bool hit = false; ///< was hit during the last tick (so a state can tell a hit from a dodge)
    friend bool operator==(const Character&, const Character&) = default;
};

struct Ball {
    Vec2 pos;
    Dir dir = Dir::E;
    int owner = kPlayer;
    int id = 0;            ///< unique per world, in throw order
    int closest = 1 << 20; ///< closest Manhattan distance to the target so far
    friend bool operator==(const Ball&, const Ball&) = default;
};

/** How a ball's flight ended (reported in TickEvents, for scores and metrics). */
struct BallEnd {
    int owner = kPlayer;
    int id = 0;
    bool hit = false; ///< it hit the owner's opponent
    int closest = 0;  ///< closest Manhattan distance to the target during its flight
};

/** What happened in one tick. Fixed capacity: the tick rule never allocates. */
struct TickEvents {
    std::array<bool, 2> moved{};    ///< the character changed cell
    std::array<bool, 2> threw{};    ///< a ball was thrown
    std::array<int, 2> hitsTaken{}; ///< balls that hit this character this tick
    /** Balls whose flight ended this tick: at most every live ball, so 2 * kMaxBallsPerSide. */
    std::array<BallEnd, 2 * kMaxBallsPerSide> ended{};
    int endedCount = 0;
    bool matchOver = false;
    int winner = -1; ///< when matchOver: kPlayer, kNpc, or -1 for a draw
};

/**
 * The whole game state. Copyable (a snapshot is a copy); equality compares everything,
 * the generator included, so determinism tests compare worlds tick by tick.
 */
struct World {
    GameConfig config;
    Arena arena;
    std::array<Character, 2> chars{};
    std::vector<Ball> balls; ///< live balls; capacity reserved up front
    Rng rng;
    std::int64_t tick = 0;      ///< ticks since the world was created
    std::int64_t matchTick = 0; ///< ticks since the current match started
    int match = 1;
    int nextBallId = 0;
    bool matchOver = false;
    int winner = -1;
    friend bool operator==(const World&, const World&) = default;
};

/** A new world: arena and obstacles from config.seed, first match ready to play. */
World makeWorld(const GameConfig& config);

/** Start the next match after matchOver: scores, balls and positions reset; arena kept. */
void startNextMatch(World& world);

/**
 * Advance one tick. Order: (1) both characters move simultaneously (blocked by walls, obstacles
 * and each other); (2) a ball now sharing a cell with its target hits it (walking into a ball
 * counts); (3) live balls fly ballSpeed cells, one cell at a time, ending on a wall, an obstacle
 * or the target (they pass through their own thrower); (4) throws: a new ball starts in the
 * thrower's cell and flies ballSpeed cells at once; (5) cooldowns tick down, the match clock runs.
 * A world that is matchOver does not change (call startNextMatch).
 */
TickEvents step(World& world, const std::array<Command, 2>& commands);

/** Where a character starts a match. */
Vec2 spawnPoint(const Arena& arena, int who);

} // namespace dodge::core
