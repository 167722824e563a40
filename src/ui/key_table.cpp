// The one key table (ui/key_table.hpp) and the lookups made from it.
#include "dodge/ui/key_table.hpp"

#include <algorithm>
#include <array>
#include <fmt/format.h>

namespace dodge::ui {

namespace {

using core::Dir;
using C = KeyContext;
using P = PaneCommand;
using S = SessionCommand;

constexpr KeyBinding
game(int k, Action a, Dir d = Dir::None, std::string_view keys = {}, std::string_view what = {}) {
    return {k, C::Game, a, d, P::None, S::None, keys, what};
}
constexpr KeyBinding session(int k, S s, std::string_view keys = {}, std::string_view what = {}) {
    return {k, C::Session, Action::Other, Dir::None, P::None, s, keys, what};
}
constexpr KeyBinding pane(int k, C c, P p, std::string_view keys = {}, std::string_view what = {}) {
    return {k, c, Action::Other, Dir::None, p, S::None, keys, what};
}

constexpr KeyBinding
watch(int k, WatchCommand w, std::string_view keys = {}, std::string_view what = {}) {
    return {k, C::Watch, Action::Other, Dir::None, P::None, S::None, keys, what, w};
}

constexpr KeyBinding
replay(int k, ReplayCommand r, std::string_view keys = {}, std::string_view what = {}) {
    return {k, C::Replay, Action::Other, Dir::None, P::None, S::None, keys, what, {}, r};
}

constexpr std::array kKeys{
    // The loop's keys: lower case only, so capitals stay free for the session and the pane.
    game(key::kUp, Action::Move, Dir::N, "arrows, w a s d, h j k l", "move one cell"),
    game('w', Action::Move, Dir::N),
    game('k', Action::Move, Dir::N),
    game(key::kDown, Action::Move, Dir::S),
    game('s', Action::Move, Dir::S),
    game('j', Action::Move, Dir::S),
    game(key::kLeft, Action::Move, Dir::W),
    game('a', Action::Move, Dir::W),
    game('h', Action::Move, Dir::W),
    game(key::kRight, Action::Move, Dir::E),
    game('d', Action::Move, Dir::E),
    game('l', Action::Move, Dir::E),
    game(' ', Action::Throw, Dir::None, "space", "throw the way you face"),
    game('p', Action::Pause, Dir::None, "p, ESC", "pause / resume"),
    game(key::kEscape, Action::Pause),
    game('?', Action::Help, Dir::None, "?", "show / hide this help"),
    game(key::kEnter, Action::Enter, Dir::None, "Enter", "next match (after a match)"),
    game('\r', Action::Enter),
    game('q', Action::Quit, Dir::None, "q", "quit"),
    game(key::kResize, Action::Resize),
    // The session's keys.
    session('1', S::ModeFsm, "1 2 3 4", "NPC mode: fsm (train), mdp, mdp-fsm, hybrid"),
    session('2', S::ModeMdp),
    session('3', S::ModeMdpFsm),
    session('4', S::ModeHybrid),
    session('m', S::CycleMode, "m", "cycle the NPC mode"),
    session('c', S::Solve, "c", "compute the policy from what was observed"),
    session('X', S::Reset, "X", "forget everything learned (asks; a backup is kept)"),
    session('+', S::Easier, "+ / -", "easier / harder: NPC mistakes +-5%"),
    session('-', S::Harder),
    // The debug pane's: v and S always, the rest only while it is open.
    pane('v', C::Pane, P::Toggle, "v", "debug pane: the NPC's values and policy"),
    pane('z', C::PaneOpen, P::Level, "z  n  V", "pane: zone/ego level, numbers and Q, visits"),
    pane('n', C::PaneOpen, P::Numbers),
    pane('V', C::PaneOpen, P::Visits),
    pane('H',
         C::PaneOpen,
         P::CursorW,
         "H J K L  P t f",
         "pane cursor, P player there, t ball, f follow"),
    pane('J', C::PaneOpen, P::CursorS),
    pane('K', C::PaneOpen, P::CursorN),
    pane('L', C::PaneOpen, P::CursorE),
    pane('P', C::PaneOpen, P::PinPlayer),
    pane('t', C::PaneOpen, P::Ball),
    pane('f', C::PaneOpen, P::Follow),
    pane('S', C::Pane, P::Step, "S", "step mode: pause, value iteration from V=0"),
    pane('.', C::PaneOpen, P::Sweep, ".  G  0", "step: one sweep, to convergence, V = 0"),
    pane('G', C::PaneOpen, P::Converge),
    pane('0', C::PaneOpen, P::ResetValues),
    // Watch mode's, while a bot plays the player's side.
    watch('>', WatchCommand::Faster, "> / <", "watch: faster / slower (1x .. as fast as it draws)"),
    watch('<', WatchCommand::Slower),
    watch('o', WatchCommand::Step, "o", "watch: one tick while paused"),
    // The replay's (dodgeball replay), with the watch keys above.
    replay('g', ReplayCommand::Seek, "g", "replay: seek to a tick (type it, Enter)"),
    replay('[', ReplayCommand::Back, "[ / ]", "replay: 100 ticks back / forward"),
    replay(']', ReplayCommand::Forward),
};

} // namespace

std::span<const KeyBinding> keyTable() {
    return kKeys;
}

KeyAction mapKey(int k) {
    for (const KeyBinding& b : kKeys) {
        if (b.key == k && b.context == C::Game) {
            return {b.action, b.dir};
        }
    }
    return {Action::Other, Dir::None};
}

PaneCommand paneCommand(int k, bool paneOpen) {
    for (const KeyBinding& b : kKeys) {
        if (b.key == k && (b.context == C::Pane || (paneOpen && b.context == C::PaneOpen))) {
            return b.pane;
        }
    }
    return P::None;
}

SessionCommand sessionCommand(int k) {
    for (const KeyBinding& b : kKeys) {
        if (b.key == k && b.context == C::Session) {
            return b.session;
        }
    }
    return S::None;
}

WatchCommand watchCommand(int k) {
    for (const KeyBinding& b : kKeys) {
        if (b.key == k && b.context == C::Watch) {
            return b.watch;
        }
    }
    return WatchCommand::None;
}

ReplayCommand replayCommand(int k) {
    for (const KeyBinding& b : kKeys) {
        if (b.key == k && b.context == C::Replay) {
            return b.replay;
        }
    }
    return ReplayCommand::None;
}

std::vector<HelpLine> keyHelp(KeyContext context) {
    std::vector<HelpLine> out;
    for (const KeyBinding& b : kKeys) {
        const bool inContext =
            b.context == context || (context == C::Pane && b.context == C::PaneOpen);
        if (inContext && !b.helpKeys.empty()) {
            out.push_back({std::string(b.helpKeys), std::string(b.helpWhat)});
        }
    }
    return out;
}

bool liveTogether(KeyContext a, KeyContext b) {
    const auto is = [&](C x, C y) { return (a == x && b == y) || (a == y && b == x); };
    return !is(C::Session, C::Replay);
}

namespace {

/** The words of a help line's keys: "p, ESC" -> p, ESC; "+ / -" -> +, -. */
std::vector<std::string_view> helpWords(std::string_view keys) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < keys.size()) {
        const std::size_t end = keys.find_first_of(" ,/", i);
        const std::size_t stop = end == std::string_view::npos ? keys.size() : end;
        if (stop > i) {
            words.push_back(keys.substr(i, stop - i));
        }
        i = stop + 1;
    }
    return words;
}

bool isArrow(int k) {
    return k == key::kUp || k == key::kDown || k == key::kLeft || k == key::kRight;
}

} // namespace

std::vector<std::string> keyTableProblems(std::span<const KeyBinding> table) {
    std::vector<std::string> problems;
    for (std::size_t i = 0; i < table.size(); ++i) {
        const KeyBinding& b = table[i];
        for (std::size_t j = i + 1; j < table.size(); ++j) {
            if (table[j].key == b.key && liveTogether(b.context, table[j].context)) {
                problems.push_back(
                    fmt::format("key {} is bound twice (rows {} and {})", keyName(b.key), i, j));
            }
        }
        if (b.context == C::Game && b.action == Action::Resize) {
            continue;
        }
        std::string_view line = b.helpKeys;
        for (std::size_t j = i; line.empty() && j-- > 0;) {
            if (table[j].context == b.context) {
                line = table[j].helpKeys;
            }
        }
        const std::string name = isArrow(b.key) ? std::string("arrows") : keyName(b.key);
        const std::vector<std::string_view> words = helpWords(line);
        if (std::find(words.begin(), words.end(), name) == words.end()) {
            problems.push_back(fmt::format(
                "key {} (row {}) has no help line{}",
                keyName(b.key),
                i,
                line.empty() ? std::string() : fmt::format(" (\"{}\" does not name it)", line)));
        }
    }
    return problems;
}

std::vector<HelpLine> replayKeyHelp() {
    // Of the game's keys the replay takes pause, help and quit; of the pane's, all but step mode
    // (the replay flashes that it is the game's); the session's keys are off.
    auto live = [](const KeyBinding& b) {
        switch (b.context) {
        case C::Game:
            return b.action == Action::Pause || b.action == Action::Help ||
                   b.action == Action::Quit;
        case C::Pane:
        case C::PaneOpen:
            return b.pane != P::Step && b.pane != P::Sweep && b.pane != P::Converge &&
                   b.pane != P::ResetValues;
        case C::Watch:
        case C::Replay:
            return true;
        case C::Session:
            return false;
        }
        return false;
    };
    std::vector<HelpLine> out;
    for (const C context : {C::Game, C::Watch, C::Replay, C::Pane}) {
        for (const KeyBinding& b : kKeys) {
            const bool inContext =
                b.context == context || (context == C::Pane && b.context == C::PaneOpen);
            if (inContext && live(b) && !b.helpKeys.empty()) {
                out.push_back({std::string(b.helpKeys), std::string(b.helpWhat)});
            }
        }
    }
    return out;
}

} // namespace dodge::ui
