/** Grid geometry: cell positions and the four compass directions. */
#pragma once

#include <array>
#include <cstdint>
#include <cstdlib>

namespace dodge::core {

/** The four moves in the paper's action order (N, E, S, W = action indices 0..3), plus None. */
enum class Dir : std::uint8_t { N = 0, E = 1, S = 2, W = 3, None = 4 };

inline constexpr std::array<Dir, 4> kDirs{Dir::N, Dir::E, Dir::S, Dir::W};

/** A cell position; x grows east, y grows south (screen order). */
struct Vec2 {
    int x = 0;
    int y = 0;
    friend constexpr bool operator==(Vec2, Vec2) = default;
    constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
    constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
};

constexpr Vec2 delta(Dir d) {
    switch (d) {
    case Dir::N:
        return {0, -1};
    case Dir::E:
        return {1, 0};
    case Dir::S:
        return {0, 1};
    case Dir::W:
        return {-1, 0};
    case Dir::None:
        break;
    }
    return {0, 0};
}

constexpr Vec2 stepFrom(Vec2 p, Dir d) {
    return p + delta(d);
}

constexpr Dir opposite(Dir d) {
    switch (d) {
    case Dir::N:
        return Dir::S;
    case Dir::E:
        return Dir::W;
    case Dir::S:
        return Dir::N;
    case Dir::W:
        return Dir::E;
    case Dir::None:
        break;
    }
    return Dir::None;
}

/** Rotate clockwise by a quarter turn (N -> E -> S -> W -> N). */
constexpr Dir turnRight(Dir d) {
    return d == Dir::None ? d : static_cast<Dir>((static_cast<int>(d) + 1) % 4);
}
constexpr Dir turnLeft(Dir d) {
    return d == Dir::None ? d : static_cast<Dir>((static_cast<int>(d) + 3) % 4);
}

constexpr int index(Dir d) {
    return static_cast<int>(d);
}
constexpr Dir dirFromIndex(int i) {
    return i >= 0 && i < 4 ? static_cast<Dir>(i) : Dir::None;
}

constexpr bool isVertical(Dir d) {
    return d == Dir::N || d == Dir::S;
}

constexpr int manhattan(Vec2 a, Vec2 b) {
    return std::abs(a.x - b.x) + std::abs(a.y - b.y);
}
constexpr int chebyshev(Vec2 a, Vec2 b) {
    const int dx = std::abs(a.x - b.x);
    const int dy = std::abs(a.y - b.y);
    return dx > dy ? dx : dy;
}

/** The letter used for a direction in scripts and on screen: n e s w, '.' for None. */
constexpr char dirLetter(Dir d) {
    constexpr char letters[] = {'n', 'e', 's', 'w', '.'};
    return letters[static_cast<int>(d)];
}

} // namespace dodge::core
