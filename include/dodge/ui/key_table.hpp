/**
 * Every key of the interactive game, once: key -> what it does, in which context, and its line in
 * the `?` help. ui::mapKey (the loop's keys), ui::paneCommand (the debug pane's),
 * app::Session::handleKey (the session's, through sessionCommand) and Renderer::builtinKeys /
 * paneKeyHelp / Session::keyHelp (the help overlay), the watch mode's keys (watchCommand) and
 * the replay's (replayCommand) all read this table, and
 * tests/ui/key_map_test.cpp checks (keyTableProblems) that no key is bound twice where both
 * bindings are live, and that every key is named by a help line.
 */
#pragma once

#include "dodge/ui/debug_pane.hpp"
#include "dodge/ui/key_map.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dodge::ui {

/** Where a key is read. Game, Session and Pane keys are live together; PaneOpen keys only while
 *  the debug pane is open (on top of the others). */
enum class KeyContext : std::uint8_t {
    Game,     ///< the loop: move, throw, pause, help, quit, Enter (mapKey)
    Session,  ///< the NPC: modes, solve, reset, difficulty (Session::handleKey; X: the loop asks)
    Pane,     ///< the debug pane, always: v, S
    PaneOpen, ///< the debug pane, while open
    Watch,    ///< watch mode (a bot plays the player's side): speed and single steps
    Replay,   ///< `dodgeball replay`: seeking (with the Watch keys for speed and steps)
};

/** What a session key does (Session::handleKey). */
enum class SessionCommand : std::uint8_t {
    None,
    ModeFsm,
    ModeMdp,
    ModeMdpFsm,
    ModeHybrid,
    CycleMode,
    Solve,
    Reset, ///< X: forget the learning; the loop asks y/n first
    Easier,
    Harder,
};

/** What a watch-mode key does (the play loop, while a bot plays the player's side). */
enum class WatchCommand : std::uint8_t { None, Slower, Faster, Step };

/** What a replay key does (`dodgeball replay`; the session's keys are not live there). */
enum class ReplayCommand : std::uint8_t { None, Seek, Back, Forward };

struct KeyBinding {
    int key = 0;
    KeyContext context = KeyContext::Game;
    Action action = Action::Other;   ///< Game
    core::Dir dir = core::Dir::None; ///< Game, Action::Move
    PaneCommand pane = PaneCommand::None;
    SessionCommand session = SessionCommand::None;
    /** The help line this key starts ("" = it shares the line of a key above it). */
    std::string_view helpKeys;
    std::string_view helpWhat;
    WatchCommand watch = WatchCommand::None;    ///< Watch
    ReplayCommand replay = ReplayCommand::None; ///< Replay
};

/** The table, in help order. */
std::span<const KeyBinding> keyTable();

/** The session's command for `key` (None when it is not a session key). */
SessionCommand sessionCommand(int key);

/** The watch-mode command for `key` (None when it is not a watch key). */
WatchCommand watchCommand(int key);

/** The replay command for `key` (None when it is not a replay key). */
ReplayCommand replayCommand(int key);

/** The help lines of one context, in table order. */
std::vector<HelpLine> keyHelp(KeyContext context);

/** Whether keys of contexts `a` and `b` are read at the same moment, so that one key bound in both
 *  would be ambiguous. Everything is live together but the session's keys and the replay's: the
 *  game does not read replay keys, and the replay reads its own keys before it turns the session's
 *  away. */
bool liveTogether(KeyContext a, KeyContext b);

/**
 * What is wrong with `table`, one line each (empty when nothing is): a key bound twice in
 * contexts that are live together, and a binding no help line names. A binding's help line is
 * its own (helpKeys), or for one without, the last line above it in the same context; it names
 * the key when one of its words (split at spaces, commas and slashes) is keyName(key), or
 * "arrows" for an arrow key. Resize is not a key anyone presses and needs no line.
 */
std::vector<std::string> keyTableProblems(std::span<const KeyBinding> table);

/** The help lines of `dodgeball replay`: the game's pause, help and quit, the watch and replay
 *  keys, and the pane's keys but step mode's (Hud::gameKeys false: the game's keys are not
 *  listed). */
std::vector<HelpLine> replayKeyHelp();

} // namespace dodge::ui
