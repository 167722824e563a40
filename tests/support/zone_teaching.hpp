/** Test helpers for the paper state's zone level: known moves taught to an NPC, and the same
 *  records again in the test's own Experience, to build a reference solver from. */
#pragma once

#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <cstddef>

namespace dodge::test {

/**
 * For the slice (player in `playerZone`, no threat): every move from every zone goes to the
 * neighbouring zone (or stays at the edge), recorded 5 times into `ex`, with reward 1 when it
 * starts in `goodZone`. So V falls with the distance to the good zone and the policy walks there.
 */
inline void
teachZones(learning::Experience& ex, const agent::PaperEncoder& enc, int playerZone, int goodZone) {
    const agent::ZoneGrid& zones = enc.zones();
    for (int z = 0; z < zones.count(); ++z) {
        for (core::Dir d : core::kDirs) {
            const int n = zones.neighbour(z, d);
            const auto s = static_cast<std::size_t>(enc.compose({z, playerZone, false}));
            const auto s1 =
                static_cast<std::size_t>(enc.compose({n < 0 ? z : n, playerZone, false}));
            for (int k = 0; k < 5; ++k) {
                ex.record(
                    s, static_cast<std::size_t>(core::index(d)), s1, z == goodZone ? 1.0 : 0.0);
            }
        }
    }
}

/**
 * What teachZones() gives `npc`'s zone level, recorded again into a fresh Experience: a reference
 * solver built from it (the default prior 1 / |S|, mean rewards, configSettings()) does not read
 * the level's model(), solverRewards() or solverSettings(), so it checks them instead of
 * repeating them.
 */
inline learning::Experience
taughtZones(const agent::LearningNpc& npc, int playerZone, int goodZone) {
    learning::Experience ex(static_cast<std::size_t>(npc.zoneEncoder().numStates()), 4);
    teachZones(ex, npc.zoneEncoder(), playerZone, goodZone);
    return ex;
}

/** The paper's solver settings as the configuration gives them. */
inline learning::ValueIterationSettings configSettings(const agent::AgentConfig& c) {
    learning::ValueIterationSettings s;
    s.gamma = c.gamma;
    s.epsilon = c.epsilon;
    return s;
}

} // namespace dodge::test
