// The debug pane's view keys (pane_keys.hpp), shared by the play loop and the replay viewer.
#include "dodge/app/pane_keys.hpp"

#include <optional>

namespace dodge::app {

namespace {

/** The message of a view command ("" for none), or nullopt when it is not a view command. */
std::optional<std::string> viewCommand(ui::PaneCommand command,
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
    case PaneCommand::CursorE:
    case PaneCommand::CursorS:
    case PaneCommand::CursorW:
        view.moveCursor(command == PaneCommand::CursorN   ? core::Dir::N
                        : command == PaneCommand::CursorE ? core::Dir::E
                        : command == PaneCommand::CursorS ? core::Dir::S
                                                          : core::Dir::W,
                        npc,
                        world);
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

} // namespace

bool applyPaneViewCommand(ui::PaneCommand command,
                          agent::DebugView& view,
                          const agent::LearningNpc& npc,
                          const core::World& world,
                          const std::function<void(std::string)>& flash) {
    std::optional<std::string> message = viewCommand(command, view, npc, world);
    if (message && !message->empty()) {
        flash(std::move(*message));
    }
    return message.has_value();
}

ui::PaneExtras paneExtras(const Session& session, PaneOwner owner) {
    ui::PaneExtras extras;
    extras.curve = session.hitsPer100Balls();
    extras.curveFill = session.curveBlockFill();
    const OnlineStatus online = session.onlineStatus();
    extras.online = owner == PaneOwner::Replay || online.threshold > 0 || online.solving ||
                    online.solves > 0 || online.policyTick >= 0;
    extras.divergence = online.divergence;
    extras.threshold = online.threshold;
    extras.solving = online.solving;
    extras.policyTick = online.policyTick;
    extras.solves = online.solves;
    extras.lastSolveMs = online.lastSolveMs;
    const agent::LearningNpc& npc = *session.npc();
    if (owner == PaneOwner::Game && !npc.hasPolicy()) {
        const std::int64_t train = session.options().trainTicks;
        extras.training =
            train > 0 ? "train " + std::to_string(npc.ticksObserved()) + "/" + std::to_string(train)
                      : "press c";
    }
    return extras;
}

void stepWhilePaused(bool paused, bool& stepOnce, const std::function<void(std::string)>& flash) {
    if (paused) {
        stepOnce = true;
    } else {
        flash("o steps one tick while paused: p pauses");
    }
}

} // namespace dodge::app
