// Zone decomposition of the arena.
#include "dodge/agent/zones.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dodge::agent {

ZoneGrid::ZoneGrid(const core::Arena& arena, int G)
    : G_(G), width_(arena.width()), height_(arena.height()) {
    if (G < 2 || G > maxZones(arena.width(), arena.height())) {
        throw std::invalid_argument(
            "zones: G must be in [2, " + std::to_string(maxZones(arena.width(), arena.height())) +
            "] for a " + std::to_string(arena.width()) + "x" + std::to_string(arena.height()) +
            " arena, got " + std::to_string(G));
    }
    for (int x = 0; x < width_; ++x) {
        column_.push_back(x * G_ / width_);
    }
    for (int y = 0; y < height_; ++y) {
        row_.push_back(y * G_ / height_);
        rowBase_.push_back(row_.back() * G_);
    }
    targets_.resize(static_cast<std::size_t>(count()));
    std::vector<int> best(static_cast<std::size_t>(count()), 1 << 30);
    // Centre of each zone in doubled coordinates (avoids halves).
    for (int z = 0; z < count(); ++z) {
        const int x0 = (zx(z) * width_ + G_ - 1) / G_;
        const int x1 = ((zx(z) + 1) * width_ + G_ - 1) / G_ - 1;
        const int y0 = (zy(z) * height_ + G_ - 1) / G_;
        const int y1 = ((zy(z) + 1) * height_ + G_ - 1) / G_ - 1;
        targets_[static_cast<std::size_t>(z)] = {(x0 + x1) / 2, (y0 + y1) / 2};
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                if (!arena.free({x, y})) {
                    continue;
                }
                const int d = std::abs(2 * x - (x0 + x1)) + std::abs(2 * y - (y0 + y1));
                if (d < best[static_cast<std::size_t>(z)]) {
                    best[static_cast<std::size_t>(z)] = d;
                    targets_[static_cast<std::size_t>(z)] = {x, y};
                }
            }
        }
    }
}

int ZoneGrid::neighbour(int zone, core::Dir d) const {
    const core::Vec2 v = core::delta(d);
    const int x = zx(zone) + v.x;
    const int y = zy(zone) + v.y;
    if (x < 0 || y < 0 || x >= G_ || y >= G_) {
        return -1;
    }
    return y * G_ + x;
}

int ZoneGrid::zoneDistance(int a, int b) const {
    return std::abs(zx(a) - zx(b)) + std::abs(zy(a) - zy(b));
}

int ZoneGrid::cellZoneDistance(core::Vec2 a, core::Vec2 b) const {
    const auto x = [this](int v) { return column_[static_cast<std::size_t>(v)]; };
    const auto y = [this](int v) { return row_[static_cast<std::size_t>(v)]; };
    return std::abs(x(a.x) - x(b.x)) + std::abs(y(a.y) - y(b.y));
}

} // namespace dodge::agent
