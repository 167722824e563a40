// computeLayout: rectangles fit the terminal and never overlap.
#include "dodge/ui/layout.hpp"

#include <doctest/doctest.h>

using dodge::ui::computeLayout;
using dodge::ui::intersect;
using dodge::ui::Layout;
using dodge::ui::Rect;

namespace {

bool inside(Rect r, int w, int h) {
    return r.empty() || (r.x >= 0 && r.y >= 0 && r.right() <= w && r.bottom() <= h);
}

void checkSane(const Layout& l, int w, int h, int arenaW, int arenaH) {
    INFO("terminal " << w << "x" << h);
    REQUIRE(l.fits);
    CHECK(inside(l.status, w, h));
    CHECK(inside(l.arena, w, h));
    CHECK(inside(l.pane, w, h));
    CHECK(l.arena.w == (arenaW + 2) * l.cellWidth);
    CHECK(l.arena.h == arenaH + 2);
    CHECK(l.status.h == dodge::ui::kStatusRows);
    CHECK(intersect(l.status, l.arena).empty());
    CHECK(intersect(l.status, l.pane).empty());
    CHECK(intersect(l.arena, l.pane).empty());
}

} // namespace

TEST_CASE("80x24 fits the default arena with square cells and a pane beside it") {
    const Layout l = computeLayout(80, 24, 25, 15, true);
    checkSane(l, 80, 24, 25, 15);
    CHECK(l.cellWidth == 2);
    CHECK(l.arena == Rect{0, 2, 54, 17});
    CHECK(l.pane == Rect{55, 2, 25, 22});
    CHECK(l.pane.w >= dodge::ui::kPaneMinWidth);
}

TEST_CASE("160x48 gives the pane the rest of the screen") {
    const Layout l = computeLayout(160, 48, 25, 15, true);
    checkSane(l, 160, 48, 25, 15);
    CHECK(l.cellWidth == 2);
    CHECK(l.pane.x == 55);
    CHECK(l.pane.right() == 160);
    CHECK(l.pane.bottom() == 48);
}

TEST_CASE("Without a pane the arena is centred and the pane is empty") {
    for (const auto& [w, h] : {std::pair{80, 24}, std::pair{160, 48}, std::pair{54, 19}}) {
        const Layout l = computeLayout(w, h, 25, 15, false);
        checkSane(l, w, h, 25, 15);
        CHECK(l.pane.empty());
        CHECK(l.arena.x == (w - l.arena.w) / 2);
    }
}

TEST_CASE("Narrow terminals get one column per cell, and lose the pane first") {
    const Layout l = computeLayout(40, 24, 25, 15, true);
    checkSane(l, 40, 24, 25, 15);
    CHECK(l.cellWidth == 1);
    CHECK(l.arena.w == 27);
    CHECK(l.pane.empty()); // 40 - 27 - 1 < kPaneMinWidth, and 5 rows below are too few
    const Layout tall = computeLayout(60, 40, 25, 15, true);
    checkSane(tall, 60, 40, 25, 15);
    CHECK(tall.cellWidth == 2);
    CHECK(tall.pane == Rect{0, 19, 60, 21}); // stacked below the arena
}

TEST_CASE("Too small: the minimum size comes from the arena") {
    const Layout l = computeLayout(30, 10, 25, 15, false);
    CHECK_FALSE(l.fits);
    CHECK(l.minWidth == 32); // the status line needs more than the 27 arena columns
    CHECK(l.minHeight == 19);
    CHECK(computeLayout(32, 19, 25, 15, true).fits);
    CHECK_FALSE(computeLayout(31, 19, 25, 15, false).fits);
    CHECK_FALSE(computeLayout(32, 18, 25, 15, false).fits);
    const Layout big = computeLayout(10, 10, 60, 30, false);
    CHECK(big.minWidth == 62);
    CHECK(big.minHeight == 34);
    for (const auto& [w, h] :
         {std::pair{0, 0}, std::pair{1, 1}, std::pair{4, 4}, std::pair{-5, -5}}) {
        CHECK_FALSE(computeLayout(w, h, 25, 15, true).fits);
    }
    checkSane(computeLayout(1000, 24, 25, 15, true), 1000, 24, 25, 15);
}
