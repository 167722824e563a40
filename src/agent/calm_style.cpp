/** @file The player's calm movement style (CalmStyle). */
#include "dodge/agent/calm_style.hpp"

#include "dodge/core/query.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::agent {

int CalmStyle::situationOf(const core::World& world, int self) {
    const core::Vec2 me = world.chars[static_cast<std::size_t>(self)].pos;
    const core::Vec2 them = world.chars[static_cast<std::size_t>(core::other(self))].pos;
    const core::Dir d = core::dominantDir(me, them);
    const int dir = d == core::Dir::None ? 0 : core::index(d);
    const int band = std::min(kBands - 1, core::manhattan(me, them) / kBandWidth);
    return dir * kBands + band;
}

core::Dir CalmStyle::moved(core::Vec2 from, core::Vec2 to) {
    if (core::manhattan(from, to) != 1) {
        return core::Dir::None;
    }
    return core::dominantDir(from, to);
}

void CalmStyle::add(int situation, int previous, int move, double n) {
    if (situation < 0 || situation >= kSituations || previous < 0 || previous >= kMoves ||
        move < 0 || move >= kMoves) {
        return;
    }
    n_[static_cast<std::size_t>((situation * kMoves + previous) * kMoves + move)] += n;
    total_ += n;
}

std::array<double, CalmStyle::kMoves> CalmStyle::distribution(int situation, int previous) const {
    std::array<double, kMoves> all{};
    std::array<double, kMoves> sit{};
    std::array<double, kMoves> cell{};
    for (int s = 0; s < kSituations; ++s) {
        for (int p = 0; p < kMoves; ++p) {
            for (int m = 0; m < kMoves; ++m) {
                const double c = n_[static_cast<std::size_t>((s * kMoves + p) * kMoves + m)];
                all[static_cast<std::size_t>(m)] += c;
                if (s == situation) {
                    sit[static_cast<std::size_t>(m)] += c;
                    if (p == previous) {
                        cell[static_cast<std::size_t>(m)] += c;
                    }
                }
            }
        }
    }
    const auto smooth = [](const std::array<double, kMoves>& counts,
                           const std::array<double, kMoves>& base) {
        double z = kBackoff;
        for (const double c : counts) {
            z += c;
        }
        std::array<double, kMoves> out{};
        for (std::size_t m = 0; m < out.size(); ++m) {
            out[m] = (counts[m] + kBackoff * base[m]) / z;
        }
        return out;
    };
    std::array<double, kMoves> uniform{};
    uniform.fill(1.0 / kMoves);
    return smooth(cell, smooth(sit, smooth(all, uniform)));
}

void CalmStyle::decay(double factor) {
    for (double& c : n_) {
        c *= factor;
    }
    total_ *= factor;
}

void CalmStyle::clear() {
    std::fill(n_.begin(), n_.end(), 0.0);
    total_ = 0;
}

bool CalmStyle::assign(const std::vector<double>& counts) {
    if (counts.size() != kSize || std::any_of(counts.begin(), counts.end(), [](double c) {
            return !(c >= 0) || !std::isfinite(c);
        })) {
        return false;
    }
    n_ = counts;
    total_ = 0;
    for (const double c : n_) {
        total_ += c;
    }
    return true;
}

} // namespace dodge::agent
