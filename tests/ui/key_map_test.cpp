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
    // Game, Session and Pane keys are all live at once, and PaneOpen keys on top of them: so no
    // key may appear twice in the table, whatever the contexts.
    const auto table = dodge::ui::keyTable();
    REQUIRE(table.size() > 30);
    for (std::size_t i = 0; i < table.size(); ++i) {
        for (std::size_t j = i + 1; j < table.size(); ++j) {
            CAPTURE(dodge::ui::keyName(table[i].key));
            CHECK(table[i].key != table[j].key);
        }
    }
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
