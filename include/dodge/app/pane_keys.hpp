/** The debug pane's view keys, its extras and the one-tick step key, as the game and the replay
 *  both take them. */
#pragma once

#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/session.hpp"
#include "dodge/core/world.hpp"
#include "dodge/ui/debug_pane.hpp"

#include <functional>
#include <string>

namespace dodge::app {

/**
 * Applies a pane command that changes only what the pane shows (level, numbers, visits, the
 * cursor, the slice's player and ball, follow) to `view`, and hands what to tell the player to
 * `flash` (not called when there is nothing to say). False when `command` is not one of them:
 * None, Toggle and the step-mode commands are the caller's (the game steps value iteration; a
 * replay does not).
 */
bool applyPaneViewCommand(ui::PaneCommand command,
                          agent::DebugView& view,
                          const agent::LearningNpc& npc,
                          const core::World& world,
                          const std::function<void(std::string)>& flash);

/** Who draws the debug pane. */
enum class PaneOwner : std::uint8_t {
    Game,   ///< the online re-solve shown once it has something to say, the training progress
    Replay, ///< the online re-solve always; no training line (the replay's keys are off)
};

/** The debug pane's extras (the learning curve, the online re-solve, the training progress)
 *  from `session`, as `owner` shows them. */
ui::PaneExtras paneExtras(const Session& session, PaneOwner owner);

/** The watch key `o` (ui::WatchCommand::Step): one tick while paused (sets `stepOnce`), else
 *  `flash` says how. */
void stepWhilePaused(bool paused, bool& stepOnce, const std::function<void(std::string)>& flash);

} // namespace dodge::app
