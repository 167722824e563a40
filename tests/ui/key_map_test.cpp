// The fixed key map: arrows, WASD and hjkl move; the loop's keys; everything else is Other.
#include "dodge/ui/key_map.hpp"

#include <doctest/doctest.h>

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
