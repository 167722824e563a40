/** The arena: a rectangle of cells bounded by walls, with seeded obstacles. */
#pragma once

#include "dodge/core/geometry.hpp"
#include "dodge/core/rng.hpp"

#include <cstdint>
#include <vector>

namespace dodge::core {

/**
 * Interior cells are (0..width-1, 0..height-1); everything outside is wall. Obstacles are
 * blocked interior cells. Invariant: all free cells are connected.
 */
class Arena {
public:
    Arena() = default;
    Arena(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    bool inside(Vec2 p) const { return p.x >= 0 && p.y >= 0 && p.x < width_ && p.y < height_; }
    /** Walkable and passable for balls: inside and not an obstacle. */
    bool free(Vec2 p) const { return inside(p) && blocked_[cellIndex(p)] == 0; }
    bool obstacle(Vec2 p) const { return inside(p) && blocked_[cellIndex(p)] != 0; }
    void setObstacle(Vec2 p, bool on) { blocked_[cellIndex(p)] = on ? 1 : 0; }
    int cellIndex(Vec2 p) const { return p.y * width_ + p.x; }
    Vec2 cellAt(int index) const { return {index % width_, index / width_}; }
    int cellCount() const { return width_ * height_; }
    int freeCount() const;
    /** True when every free cell can reach every other. */
    bool connected() const;

    friend bool operator==(const Arena&, const Arena&) = default;

private:
    int width_ = 0;
    int height_ = 0;
    std::vector<std::uint8_t> blocked_;
};

/**
 * Place `count` obstacle blocks (1x1, 1x2 or 2x1, 2x2) from `rng`, keeping the spawn areas and
 * the free space connected. Gives up on a block after a bounded number of tries, so tiny arenas
 * simply get fewer obstacles.
 */
void placeObstacles(Arena& arena, int count, Rng& rng);

} // namespace dodge::core
