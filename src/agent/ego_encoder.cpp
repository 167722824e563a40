// The egocentric cell-level state.
#include "dodge/agent/ego_encoder.hpp"

#include "dodge/core/query.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace dodge::agent {

namespace {
int band(int distance) {
    return distance < 4 ? 0 : (distance <= 9 ? 1 : 2);
}
} // namespace

int EgoEncoder::compose(const Features& f) const {
    int ball = f.ball;
    if (ball >= 2 && f.poised) {
        ball = kFlyingValues + (core::index(f.ballDir) * 3 + f.offset + 1) * kPoisedEtaBuckets +
               f.eta - 1;
    } else if (ball >= 2) {
        ball = 2 + (core::index(f.ballDir) * 3 + f.offset + 1) * kEtaBuckets + f.eta - 1;
    }
    int s = ball * 16 + f.walls;
    if (withOpponent_) {
        s = s * 12 + core::index(f.opponentDir) * 3 + f.opponentBand;
    }
    return s;
}

EgoEncoder::Features EgoEncoder::decode(int s) const {
    Features f;
    if (withOpponent_) {
        const int o = s % 12;
        f.opponentDir = core::dirFromIndex(o / 3);
        f.opponentBand = o % 3;
        s /= 12;
    }
    f.walls = s % 16;
    f.ball = s / 16;
    if (f.ball >= kFlyingValues) {
        const int b = f.ball - kFlyingValues;
        f.poised = true;
        f.eta = b % kPoisedEtaBuckets + 1;
        f.offset = (b / kPoisedEtaBuckets) % 3 - 1;
        f.ballDir = core::dirFromIndex(b / kPoisedEtaBuckets / 3);
    } else if (f.ball >= 2) {
        const int b = f.ball - 2;
        f.eta = b % kEtaBuckets + 1;
        f.offset = (b / kEtaBuckets) % 3 - 1;
        f.ballDir = core::dirFromIndex(b / kEtaBuckets / 3);
    }
    return f;
}

int EgoEncoder::turned(int s, int quarterTurns) const {
    Features f = decode(s);
    for (int k = 0; k < ((quarterTurns % 4) + 4) % 4; ++k) {
        if (f.ball >= 2) {
            // offset: x of the ball minus self's for a vertical flight, y for a horizontal one;
            // a clockwise turn maps (x, y) to (-y, x).
            if (!core::isVertical(f.ballDir)) {
                f.offset = -f.offset;
            }
            f.ballDir = core::turnRight(f.ballDir);
        }
        int walls = 0;
        for (core::Dir d : core::kDirs) {
            if ((f.walls >> core::index(d)) & 1) {
                walls |= 1 << core::index(core::turnRight(d));
            }
        }
        f.walls = walls;
        f.opponentDir = core::turnRight(f.opponentDir);
    }
    return compose(f);
}

EgoEncoder::Features EgoEncoder::features(const core::World& w, int self) const {
    Features f;
    const auto& me = w.chars[static_cast<std::size_t>(self)];
    const auto& them = w.chars[static_cast<std::size_t>(core::other(self))];
    if (me.hit) {
        f.ball = 1;
    } else {
        const int speed = std::max(1, w.config.ballSpeed);
        const core::Threat t = core::nearestThreat(w, self, kEtaBuckets * speed, 1);
        if (t.found) {
            f.ball = 2;
            f.ballDir = t.dir;
            f.offset = t.offset;
            f.eta = std::min(t.eta, kEtaBuckets);
        } else if (const core::Threat p = core::poisedOpponent(w, self, poisedWindow(w)); p.found) {
            f.ball = 2;
            f.poised = true;
            f.ballDir = p.dir;
            f.offset = p.offset;
            f.eta = p.eta;
        }
    }
    // core::canMove(w, self, d) for the four moves, inlined (it runs four times per encode):
    // blocked when the target is a wall or an obstacle, or the opponent stands on it.
    for (core::Dir d : core::kDirs) {
        const core::Vec2 t = core::stepFrom(me.pos, d);
        if (!(w.arena.free(t) && !(t == them.pos))) {
            f.walls |= 1 << core::index(d);
        }
    }
    if (withOpponent_) {
        const core::Dir d = core::dominantDir(me.pos, them.pos);
        f.opponentDir = d == core::Dir::None ? core::Dir::N : d;
        f.opponentBand = band(core::manhattan(me.pos, them.pos));
    }
    return f;
}

bool EgoEncoder::takeover(const core::World& w, int self) {
    if (w.chars[static_cast<std::size_t>(self)].hit) {
        return true;
    }
    const int speed = std::max(1, w.config.ballSpeed);
    return core::nearestThreat(w, self, kEtaBuckets * speed, 1).found ||
           core::poisedOpponent(w, self, poisedWindow(w)).found;
}

int EgoEncoder::encode(const core::World& w, int self) const {
    return compose(features(w, self));
}

std::string EgoEncoder::describe(int s) const {
    const Features f = decode(s);
    std::string out;
    if (f.ball == 0) {
        out = "no ball";
    } else if (f.ball == 1) {
        out = "hit";
    } else {
        out = std::string(f.poised ? "opponent poised, its ball would fly " : "ball flying ") +
              static_cast<char>(std::toupper(core::dirLetter(f.ballDir))) + ", offset " +
              std::to_string(f.offset) + ", eta " + std::to_string(f.eta);
    }
    out += ", blocked ";
    for (core::Dir d : core::kDirs) {
        if ((f.walls >> core::index(d)) & 1) {
            out += static_cast<char>(std::toupper(core::dirLetter(d)));
        }
    }
    if ((f.walls & 15) == 0) {
        out += "-";
    }
    if (withOpponent_) {
        static const char* bands[] = {"near", "mid", "far"};
        out += std::string(", opponent ") +
               static_cast<char>(std::toupper(core::dirLetter(f.opponentDir))) + " " +
               bands[f.opponentBand];
    }
    return out;
}

int EgoEncoder::encodeWithReward(const core::World& after,
                                 int self,
                                 const RewardWeights& w,
                                 double& reward) const {
    // The reward from the features: ball 1 = self was hit; ball >= 2 with offset 0 = an opponent
    // ball on my line, coming at me; with the opponent features, the safe-distance bonus.
    const Features f = features(after, self);
    double r = 0;
    if (f.ball == 1) {
        r -= w.hit;
    } else if (f.ball >= 2 && !f.poised && f.offset == 0) {
        r -= w.near;
    }
    if (withOpponent_) {
        const auto& me = after.chars[static_cast<std::size_t>(self)];
        const auto& them = after.chars[static_cast<std::size_t>(core::other(self))];
        const double d = core::manhattan(me.pos, them.pos);
        r += w.distance * std::max(0.0, 1.0 - std::abs(d - w.safeCells) / w.safeCells);
    }
    reward = r;
    return compose(f);
}

} // namespace dodge::agent
