/** Test helpers: build a World from an ASCII board, and draw a World back as ASCII. */
#pragma once

#include "dodge/core/world.hpp"

#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dodge::test {

/**
 * What a board does not say. The board gives the interior cells only (walls are implicit, all
 * around), so its size becomes config.width x config.height; obstacles come from the board, never
 * from the seed.
 */
struct BoardOptions {
    core::GameConfig config = plainConfig();
    /** Owner of every ball drawn on the board, unless ballOwners says otherwise. */
    int ballOwner = core::kNpc;
    /** Owners of the balls in reading order (row by row, left to right); overrides ballOwner. */
    std::vector<int> ballOwners;

    /** Rules with nothing random and no match end in sight: no obstacles, no limits. */
    static core::GameConfig plainConfig() {
        core::GameConfig c;
        c.obstacles = 0;
        c.scoreLimit = 0;
        c.timeLimit = 0;
        return c;
    }
};

/**
 * A World from rows of the interior, one char per cell:
 *   `.` free   `#` obstacle   `@` the player   `N` the NPC
 *   `>` `<` `^` `v` a ball flying east / west / north / south (owner: BoardOptions)
 * Both characters must appear exactly once. Facing keeps makeWorld's default (player east,
 * NPC west); cooldowns are 0. Throws std::invalid_argument on a malformed board.
 */
inline core::World worldFromAscii(const std::vector<std::string_view>& rows,
                                  const BoardOptions& options = {}) {
    if (rows.empty() || rows.front().empty()) {
        throw std::invalid_argument("empty board");
    }
    core::GameConfig config = options.config;
    config.width = static_cast<int>(rows.front().size());
    config.height = static_cast<int>(rows.size());
    config.obstacles = 0;
    core::World w = core::makeWorld(config);
    int players = 0;
    int npcs = 0;
    std::size_t ballIndex = 0;
    for (int y = 0; y < config.height; ++y) {
        const std::string_view row = rows[static_cast<std::size_t>(y)];
        if (static_cast<int>(row.size()) != config.width) {
            throw std::invalid_argument("board rows differ in length");
        }
        for (int x = 0; x < config.width; ++x) {
            const core::Vec2 p{x, y};
            core::Dir ballDir = core::Dir::None;
            switch (row[static_cast<std::size_t>(x)]) {
            case '.':
                break;
            case '#':
                w.arena.setObstacle(p, true);
                break;
            case '@':
                w.chars[core::kPlayer].pos = p;
                ++players;
                break;
            case 'N':
                w.chars[core::kNpc].pos = p;
                ++npcs;
                break;
            case '>':
                ballDir = core::Dir::E;
                break;
            case '<':
                ballDir = core::Dir::W;
                break;
            case '^':
                ballDir = core::Dir::N;
                break;
            case 'v':
                ballDir = core::Dir::S;
                break;
            default:
                throw std::invalid_argument(std::string("unknown board char '") +
                                            row[static_cast<std::size_t>(x)] + "'");
            }
            if (ballDir != core::Dir::None) {
                core::Ball b;
                b.pos = p;
                b.dir = ballDir;
                b.owner = ballIndex < options.ballOwners.size() ? options.ballOwners[ballIndex]
                                                                : options.ballOwner;
                b.id = w.nextBallId++;
                ++ballIndex;
                w.balls.push_back(b);
            }
        }
    }
    if (players != 1 || npcs != 1) {
        throw std::invalid_argument("a board needs exactly one '@' and one 'N'");
    }
    for (core::Ball& b : w.balls) {
        b.closest =
            core::manhattan(b.pos, w.chars[static_cast<std::size_t>(core::other(b.owner))].pos);
    }
    return w;
}

/** The glyph of a ball flying in d. */
inline char ballGlyph(core::Dir d) {
    switch (d) {
    case core::Dir::N:
        return '^';
    case core::Dir::E:
        return '>';
    case core::Dir::S:
        return 'v';
    case core::Dir::W:
        return '<';
    case core::Dir::None:
        break;
    }
    return '?';
}

/**
 * The world as a board in the same alphabet, framed by its walls (`+--+`, `|`), then one line
 * of state and one line per ball. Several balls in one cell draw as `*`; a character drawn over a
 * ball hides it (the ball lines still list it). For failure messages: INFO(render(world)).
 */
inline std::string render(const core::World& w) {
    const int width = w.arena.width();
    const int height = w.arena.height();
    std::vector<std::string> grid(static_cast<std::size_t>(height),
                                  std::string(static_cast<std::size_t>(width), '.'));
    auto cell = [&](core::Vec2 p) -> char& {
        return grid[static_cast<std::size_t>(p.y)][static_cast<std::size_t>(p.x)];
    };
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (w.arena.obstacle({x, y})) {
                cell({x, y}) = '#';
            }
        }
    }
    for (const core::Ball& b : w.balls) {
        if (w.arena.inside(b.pos)) {
            char& c = cell(b.pos);
            c = c == '.' ? ballGlyph(b.dir) : '*';
        }
    }
    for (int who = 0; who < 2; ++who) {
        const core::Vec2 p = w.chars[static_cast<std::size_t>(who)].pos;
        if (w.arena.inside(p)) {
            cell(p) = who == core::kPlayer ? '@' : 'N';
        }
    }
    std::ostringstream out;
    std::string edge = "+"; // (not "+" + string: GCC's -O3 -Wrestrict false positive)
    edge.append(static_cast<std::size_t>(width), '-');
    edge += "+\n";
    out << "\n" << edge;
    for (const std::string& row : grid) {
        out << "|" << row << "|\n";
    }
    out << edge;
    out << "tick " << w.tick << " (match " << w.match << ", tick " << w.matchTick << ")"
        << (w.matchOver ? " OVER" : "") << "; score @" << w.chars[0].score << " N"
        << w.chars[1].score;
    for (int who = 0; who < 2; ++who) {
        const core::Character& c = w.chars[static_cast<std::size_t>(who)];
        out << "; " << (who == core::kPlayer ? '@' : 'N') << " (" << c.pos.x << "," << c.pos.y
            << ") facing " << core::dirLetter(c.facing) << " cooldown " << c.cooldown
            << (c.hit ? " HIT" : "");
    }
    out << "\n";
    for (const core::Ball& b : w.balls) {
        out << "ball " << b.id << " of " << (b.owner == core::kPlayer ? '@' : 'N') << " at ("
            << b.pos.x << "," << b.pos.y << ") flying " << core::dirLetter(b.dir) << ", closest "
            << b.closest << "\n";
    }
    return out.str();
}

/** Step once with the two commands (player first). */
inline core::TickEvents step(core::World& w, core::Command player, core::Command npc = {}) {
    return core::step(w, {player, npc});
}

/** Shorthands for commands. */
inline core::Command move(core::Dir d) {
    return {d, core::Dir::None};
}
inline core::Command throwAt(core::Dir d) {
    return {core::Dir::None, d};
}
inline constexpr core::Command kStand{};

} // namespace dodge::test
