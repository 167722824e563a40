/** The debug pane's view keys, as the game and the replay both take them. */
#pragma once

#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/core/world.hpp"
#include "dodge/ui/debug_pane.hpp"

#include <optional>
#include <string>

namespace dodge::app {

/**
 * Applies a pane command that changes only what the pane shows (level, numbers, visits, the
 * cursor, the slice's player and ball, follow) to `view`. Returns the message to flash ("" for
 * none), or std::nullopt when `command` is not one of them: None, Toggle and the step-mode
 * commands are the caller's (the game steps value iteration; a replay does not).
 */
std::optional<std::string> applyPaneViewCommand(ui::PaneCommand command,
                                                agent::DebugView& view,
                                                const agent::LearningNpc& npc,
                                                const core::World& world);

} // namespace dodge::app
