/** Test helper: tick an app::Session as the play loop does, without a terminal. */
#pragma once

#include "dodge/app/session.hpp"

namespace dodge::test {

/** Tick `s` `n` times, starting the next match whenever one ends. */
inline void tickSome(app::Session& s, int n) {
    for (int i = 0; i < n; ++i) {
        if (s.world().matchOver) {
            s.startNextMatch();
        }
        s.tick();
    }
}

} // namespace dodge::test
