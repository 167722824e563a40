// The fixed key map: arrows, WASD and hjkl move; the loop's keys; everything else is Other.
#include "dodge/ui/key_map.hpp"
#include "dodge/ui/key_table.hpp"
#include "dodge/ui/renderer.hpp"

#include <algorithm>
#include <doctest/doctest.h>
#include <string>
#include <vector>

using dodge::core::Dir;
using dodge::ui::Action;
using dodge::ui::mapKey;
namespace key = dodge::ui::key;

TEST_CASE("Every movement key moves the right way") {
    const struct {
        int k;
        Dir d;
    } moves[] = {{key::kUp, Dir::N},
                 {'w', Dir::N},
                 {'k', Dir::N},
                 {key::kDown, Dir::S},
                 {'s', Dir::S},
                 {'j', Dir::S},
                 {key::kLeft, Dir::W},
                 {'a', Dir::W},
                 {'h', Dir::W},
                 {key::kRight, Dir::E},
                 {'d', Dir::E},
                 {'l', Dir::E}};
    for (const auto& m : moves) {
        INFO("key " << dodge::ui::keyName(m.k));
        CHECK(mapKey(m.k).action == Action::Move);
        CHECK(mapKey(m.k).dir == m.d);
    }
}

TEST_CASE("The loop's own keys") {
    CHECK(mapKey(' ').action == Action::Throw);
    CHECK(mapKey('p').action == Action::Pause);
    CHECK(mapKey(key::kEscape).action == Action::Pause);
    CHECK(mapKey('?').action == Action::Help);
    CHECK(mapKey('q').action == Action::Quit);
    CHECK(mapKey(key::kEnter).action == Action::Enter);
    CHECK(mapKey('\r').action == Action::Enter);
    CHECK(mapKey(key::kResize).action == Action::Resize);
    for (int k : {int{'m'},
                  int{'c'},
                  int{'1'},
                  int{'W'},
                  int{'Q'},
                  int{'X'},
                  int{'+'},
                  key::kF1,
                  key::kUnknown}) {
        CHECK(mapKey(k).action == Action::Other);
    }
}

TEST_CASE("Key names") {
    CHECK(dodge::ui::keyName(' ') == "space");
    CHECK(dodge::ui::keyName('x') == "x");
    CHECK(dodge::ui::keyName(key::kF1 + 2) == "F3");
    CHECK(dodge::ui::keyName(1) == "^A");
}

TEST_CASE("key table: no key is bound twice where both bindings are live") {
    const auto table = dodge::ui::keyTable();
    REQUIRE(table.size() > 30);
    const std::vector<std::string> problems = dodge::ui::keyTableProblems(table);
    for (const std::string& p : problems) {
        MESSAGE(p);
    }
    CHECK(problems.empty());
}

TEST_CASE("key table: the check finds a collision and a key without help") {
    using dodge::ui::KeyBinding;
    using dodge::ui::KeyContext;
    using dodge::ui::PaneCommand;
    using dodge::ui::SessionCommand;
    // The real table plus one row: what keyTableProblems says of it.
    const auto with = [](KeyBinding extra) {
        std::vector<KeyBinding> t(dodge::ui::keyTable().begin(), dodge::ui::keyTable().end());
        t.push_back(extra);
        return dodge::ui::keyTableProblems(t);
    };
    // A row of `context` for `k` with a help line naming it ("" for none).
    const auto row = [](int k, KeyContext context, std::string_view help) {
        KeyBinding r;
        r.key = k;
        r.context = context;
        r.pane = context == KeyContext::PaneOpen ? PaneCommand::Numbers : PaneCommand::None;
        r.watch = context == KeyContext::Watch ? dodge::ui::WatchCommand::Step
                                               : dodge::ui::WatchCommand::None;
        r.session = context == KeyContext::Session ? SessionCommand::Solve : SessionCommand::None;
        r.helpKeys = help;
        r.helpWhat = help.empty() ? "" : "something";
        return r;
    };
    // 'c' (the session's solve) bound again for the pane, with its own help line: a collision.
    std::vector<std::string> p = with(row('c', KeyContext::PaneOpen, "c"));
    REQUIRE(p.size() == 1);
    CHECK(p[0].find("key c is bound twice") != std::string::npos);
    // 'q' (quit) again as a watch key: Game and Watch are live together.
    CHECK(with(row('q', KeyContext::Watch, "q")).size() == 1);
    // 'g' (the replay's seek) as a session key: the two are never read at once, so no problem.
    CHECK(with(row('g', KeyContext::Session, "g")).empty());
    CHECK_FALSE(dodge::ui::liveTogether(KeyContext::Session, KeyContext::Replay));
    CHECK(dodge::ui::liveTogether(KeyContext::Pane, KeyContext::PaneOpen));
    // A new session key with no help line: it would share "+ / -", which does not name it.
    KeyBinding b = row('r', KeyContext::Session, "");
    p = with(b);
    REQUIRE(p.size() == 1);
    CHECK(p[0].find("key r") != std::string::npos);
    CHECK(p[0].find("has no help line") != std::string::npos);
    // A first row of a context without help: no line above it at all.
    const KeyBinding lone[] = {b};
    p = dodge::ui::keyTableProblems(lone);
    REQUIRE(p.size() == 1);
    CHECK(p[0].find("has no help line") != std::string::npos);
    // The same key with help naming it is fine; "arrows" names the arrow keys.
    b.helpKeys = "r";
    b.helpWhat = "reset";
    const KeyBinding named[] = {b};
    CHECK(dodge::ui::keyTableProblems(named).empty());
    KeyBinding up;
    up.key = key::kUp;
    up.action = Action::Move;
    up.dir = Dir::N;
    up.helpKeys = "arrows";
    up.helpWhat = "move";
    KeyBinding down = up;
    down.key = key::kDown;
    down.dir = Dir::S;
    down.helpKeys = {};
    const KeyBinding arrows[] = {up, down};
    CHECK(dodge::ui::keyTableProblems(arrows).empty());
}

TEST_CASE("key table: every lookup and every help line comes from it") {
    using dodge::ui::KeyContext;
    int helpLines = 0;
    for (const dodge::ui::KeyBinding& b : dodge::ui::keyTable()) {
        CAPTURE(dodge::ui::keyName(b.key));
        const dodge::ui::KeyAction a = dodge::ui::mapKey(b.key);
        switch (b.context) {
        case KeyContext::Game:
            CHECK(a.action == b.action);
            CHECK(a.dir == b.dir);
            CHECK(a.action != dodge::ui::Action::Other);
            break;
        case KeyContext::Session:
            CHECK(a.action == dodge::ui::Action::Other); // reaches the session
            CHECK(dodge::ui::sessionCommand(b.key) == b.session);
            CHECK(b.session != dodge::ui::SessionCommand::None);
            CHECK(dodge::ui::paneCommand(b.key, true) == dodge::ui::PaneCommand::None);
            break;
        case KeyContext::Pane:
            CHECK(dodge::ui::paneCommand(b.key, false) == b.pane);
            CHECK(a.action == dodge::ui::Action::Other);
            break;
        case KeyContext::PaneOpen:
            CHECK(dodge::ui::paneCommand(b.key, false) == dodge::ui::PaneCommand::None);
            CHECK(dodge::ui::paneCommand(b.key, true) == b.pane);
            CHECK(a.action == dodge::ui::Action::Other);
            break;
        case KeyContext::Watch:
            CHECK(dodge::ui::watchCommand(b.key) == b.watch);
            CHECK(b.watch != dodge::ui::WatchCommand::None);
            CHECK(a.action == dodge::ui::Action::Other);
            CHECK(dodge::ui::sessionCommand(b.key) == dodge::ui::SessionCommand::None);
            CHECK(dodge::ui::paneCommand(b.key, true) == dodge::ui::PaneCommand::None);
            break;
        case KeyContext::Replay:
            CHECK(dodge::ui::replayCommand(b.key) == b.replay);
            CHECK(b.replay != dodge::ui::ReplayCommand::None);
            CHECK(a.action == dodge::ui::Action::Other);
            CHECK(dodge::ui::watchCommand(b.key) == dodge::ui::WatchCommand::None);
            CHECK(dodge::ui::sessionCommand(b.key) == dodge::ui::SessionCommand::None);
            CHECK(dodge::ui::paneCommand(b.key, true) == dodge::ui::PaneCommand::None);
            break;
        }
        helpLines += b.helpKeys.empty() ? 0 : 1;
    }
    // The help overlay's three lists are the table's help lines, nothing else.
    CHECK(dodge::ui::Renderer::builtinKeys().size() +
              dodge::ui::keyHelp(KeyContext::Session).size() + dodge::ui::paneKeyHelp().size() +
              dodge::ui::keyHelp(KeyContext::Watch).size() +
              dodge::ui::keyHelp(KeyContext::Replay).size() ==
          static_cast<std::size_t>(helpLines));
    CHECK(dodge::ui::keyHelp(KeyContext::Replay).size() == 2);
    CHECK(dodge::ui::replayCommand('x') == dodge::ui::ReplayCommand::None);
    CHECK(dodge::ui::keyHelp(KeyContext::Watch).size() == 2);
    CHECK(dodge::ui::mapKey('x').action == dodge::ui::Action::Other); // unbound
    CHECK(dodge::ui::sessionCommand('x') == dodge::ui::SessionCommand::None);
    CHECK(dodge::ui::watchCommand('x') == dodge::ui::WatchCommand::None);
}

TEST_CASE("key table: the replay's help is the keys the replay takes") {
    using dodge::ui::HelpLine;
    std::vector<std::string> keys;
    for (const HelpLine& l : dodge::ui::replayKeyHelp()) {
        keys.push_back(l.keys);
    }
    auto has = [&](const std::string& k) {
        return std::find(keys.begin(), keys.end(), k) != keys.end();
    };
    for (const char* k : {"p, ESC", "?", "q", "> / <", "o", "g", "[ / ]", "v", "z  n  V"}) {
        CAPTURE(k);
        CHECK(has(k));
    }
    for (const char* k : {"space", "Enter", "1 2 3 4", "c", "X", "S", ".  G  0"}) {
        CAPTURE(k);
        CHECK_FALSE(has(k));
    }
    // Each line once; every line is one of the table's.
    const std::vector<HelpLine> lines = dodge::ui::replayKeyHelp();
    for (std::size_t i = 0; i < keys.size(); ++i) {
        CHECK(std::count(keys.begin(), keys.end(), keys[i]) == 1);
        bool inTable = false;
        for (const dodge::ui::KeyBinding& b : dodge::ui::keyTable()) {
            inTable = inTable || (b.helpKeys == lines[i].keys && b.helpWhat == lines[i].what);
        }
        CHECK(inTable);
    }
}
