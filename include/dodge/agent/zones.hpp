/** The paper's zone decomposition: the arena cut into G x G rectangles of cells. */
#pragma once

#include "dodge/core/arena.hpp"

#include <vector>

namespace dodge::agent {

/**
 * Zone (zx, zy) holds the cells with x * G / width == zx and y * G / height == zy, so zones differ
 * in size by at most one cell. Requires 2 <= G <= min(width, height). Zone index = zy * G + zx.
 */
class ZoneGrid {
public:
    ZoneGrid() = default;
    ZoneGrid(const core::Arena& arena, int G);

    int G() const { return G_; }
    int count() const { return G_ * G_; }
    /** The zone of an arena cell (tables, not divisions: it runs several times per tick). */
    int zoneOf(core::Vec2 cell) const {
        return rowBase_[static_cast<std::size_t>(cell.y)] +
               column_[static_cast<std::size_t>(cell.x)];
    }
    int zx(int zone) const { return zone % G_; }
    int zy(int zone) const { return zone / G_; }
    /** The zone one step in direction d, or -1 past the edge. */
    int neighbour(int zone, core::Dir d) const;
    /** A free cell of the zone nearest its centre (the walking target for a goal zone); if the
     *  zone has no free cell, the centre itself. */
    core::Vec2 target(int zone) const { return targets_[static_cast<std::size_t>(zone)]; }
    /** Manhattan distance between zones, in zones. */
    int zoneDistance(int a, int b) const;
    /** zoneDistance(zoneOf(a), zoneOf(b)), without the divisions. */
    int cellZoneDistance(core::Vec2 a, core::Vec2 b) const;

    /** The largest G this arena allows. */
    static int maxZones(int width, int height) { return width < height ? width : height; }

private:
    int G_ = 0;
    int width_ = 1;
    int height_ = 1;
    std::vector<core::Vec2> targets_;
    std::vector<int> column_;  ///< x -> x * G / width
    std::vector<int> row_;     ///< y -> y * G / height
    std::vector<int> rowBase_; ///< y -> row_[y] * G
};

} // namespace dodge::agent
