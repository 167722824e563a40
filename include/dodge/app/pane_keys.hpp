/** The debug pane's view keys, as the game and the replay both take them. */
#pragma once

#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/learning_npc.hpp"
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

} // namespace dodge::app
