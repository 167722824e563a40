// Arena geometry, connectivity check and seeded obstacle placement.
#include "dodge/core/arena.hpp"

#include "dodge/core/world.hpp"

#include <algorithm>

namespace dodge::core {

Arena::Arena(int width, int height)
    : width_(width), height_(height), blocked_(static_cast<std::size_t>(width * height), 0) {}

int Arena::freeCount() const {
    return static_cast<int>(std::count(blocked_.begin(), blocked_.end(), std::uint8_t{0}));
}

bool Arena::connected() const {
    const int total = freeCount();
    if (total == 0) {
        return true;
    }
    std::vector<std::uint8_t> seen(blocked_.size(), 0);
    std::vector<int> stack;
    const auto first = std::find(blocked_.begin(), blocked_.end(), std::uint8_t{0});
    stack.push_back(static_cast<int>(first - blocked_.begin()));
    seen[static_cast<std::size_t>(stack.back())] = 1;
    int reached = 0;
    while (!stack.empty()) {
        const Vec2 p = cellAt(stack.back());
        stack.pop_back();
        ++reached;
        for (Dir d : kDirs) {
            const Vec2 q = stepFrom(p, d);
            if (free(q) && seen[static_cast<std::size_t>(cellIndex(q))] == 0) {
                seen[static_cast<std::size_t>(cellIndex(q))] = 1;
                stack.push_back(cellIndex(q));
            }
        }
    }
    return reached == total;
}

void placeObstacles(Arena& arena, int count, Rng& rng) {
    constexpr std::array<Vec2, 4> kShapes{Vec2{1, 1}, Vec2{2, 1}, Vec2{1, 2}, Vec2{2, 2}};
    const Vec2 spawns[2] = {spawnPoint(arena, kPlayer), spawnPoint(arena, kNpc)};
    for (int placed = 0; placed < count; ++placed) {
        for (int attempt = 0; attempt < 50; ++attempt) {
            const Vec2 shape = kShapes[static_cast<std::size_t>(rng.below(4))];
            if (arena.width() <= shape.x + 2 || arena.height() <= shape.y + 2) {
                break;
            }
            // Keep one free cell between obstacles and the walls so the border stays walkable.
            const Vec2 origin{1 + rng.below(arena.width() - shape.x - 1),
                              1 + rng.below(arena.height() - shape.y - 1)};
            bool ok = true;
            for (int dy = 0; dy < shape.y && ok; ++dy) {
                for (int dx = 0; dx < shape.x && ok; ++dx) {
                    const Vec2 c{origin.x + dx, origin.y + dy};
                    ok =
                        arena.free(c) && chebyshev(c, spawns[0]) > 2 && chebyshev(c, spawns[1]) > 2;
                }
            }
            if (!ok) {
                continue;
            }
            for (int dy = 0; dy < shape.y; ++dy) {
                for (int dx = 0; dx < shape.x; ++dx) {
                    arena.setObstacle({origin.x + dx, origin.y + dy}, true);
                }
            }
            if (arena.connected()) {
                break;
            }
            for (int dy = 0; dy < shape.y; ++dy) {
                for (int dx = 0; dx < shape.x; ++dx) {
                    arena.setObstacle({origin.x + dx, origin.y + dy}, false);
                }
            }
        }
    }
}

} // namespace dodge::core
