// The debug pane's view keys (pane_keys.hpp), shared by the play loop and the replay viewer.
#include "dodge/app/pane_keys.hpp"

namespace dodge::app {

std::optional<std::string> applyPaneViewCommand(ui::PaneCommand command,
                                                agent::DebugView& view,
                                                const agent::LearningNpc& npc,
                                                const core::World& world) {
    using ui::PaneCommand;
    switch (command) {
    case PaneCommand::Level:
        if (!view.toggleLevel(npc)) {
            return "the paper's state has only the zone level";
        }
        return view.level() == agent::ViewLevel::Zone
                   ? "pane: zone level (the paper's state: where to go)"
                   : "pane: ego level (cells: how to dodge)";
    case PaneCommand::Numbers:
        view.toggleNumbers();
        return "";
    case PaneCommand::Visits:
        view.toggleVisits();
        return "";
    case PaneCommand::CursorN:
        view.moveCursor(core::Dir::N, npc, world);
        return "";
    case PaneCommand::CursorE:
        view.moveCursor(core::Dir::E, npc, world);
        return "";
    case PaneCommand::CursorS:
        view.moveCursor(core::Dir::S, npc, world);
        return "";
    case PaneCommand::CursorW:
        view.moveCursor(core::Dir::W, npc, world);
        return "";
    case PaneCommand::PinPlayer:
        return view.pinPlayer(npc, world) ? "slice: the player stands at the cursor (f follows)"
                                          : "the player cannot stand on an obstacle";
    case PaneCommand::Ball: {
        const agent::BallSlice b = view.cycleBall();
        const bool zone = view.level() == agent::ViewLevel::Zone;
        return b == agent::BallSlice::Live
                   ? (zone ? "slice: threat as in the game" : "slice: balls as in the game")
               : b == agent::BallSlice::Off ? (zone ? "slice: no threat" : "slice: no ball")
               : zone                       ? "slice: threat (a ball near the NPC)"
                      : "slice: a ball from the east on the NPC's line, 2 ticks away";
    }
    case PaneCommand::Follow:
        view.follow();
        return "pane follows the game";
    case PaneCommand::None:
    case PaneCommand::Toggle:
    case PaneCommand::Step:
    case PaneCommand::Sweep:
    case PaneCommand::Converge:
    case PaneCommand::ResetValues:
        break;
    }
    return std::nullopt;
}

} // namespace dodge::app
