// Renderer: the arena, status line, overlays and too-small screen as ASCII art.
#include "dodge/ui/key_table.hpp"
#include "dodge/ui/renderer.hpp"

#include <doctest/doctest.h>
#include <string>
#include <vector>

using dodge::core::Ball;
using dodge::core::Dir;
using dodge::core::GameConfig;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::World;
using dodge::ui::FrameBuffer;
using dodge::ui::Glyphs;
using dodge::ui::Hud;
using dodge::ui::Renderer;

using Rows = std::vector<std::string>;

namespace {

/** A 6x3 arena: one obstacle, the player facing east, the NPC west, one ball each. */
World smallWorld() {
    GameConfig cfg;
    cfg.width = 6;
    cfg.height = 3;
    cfg.obstacles = 0;
    World w = dodge::core::makeWorld(cfg);
    w.arena.setObstacle({2, 0}, true);
    w.chars[kPlayer].pos = {0, 1};
    w.chars[kPlayer].facing = Dir::E;
    w.chars[kNpc].pos = {5, 1};
    w.chars[kNpc].facing = Dir::W;
    w.balls.push_back(Ball{{2, 2}, Dir::E, kPlayer, 0});
    w.balls.push_back(Ball{{4, 2}, Dir::W, kNpc, 1});
    return w;
}

std::string joined(const FrameBuffer& b) {
    std::string s;
    for (const std::string& r : b.toText()) {
        s += r + "\n";
    }
    return s;
}

bool contains(const FrameBuffer& b, const std::string& needle) {
    return joined(b).find(needle) != std::string::npos;
}

} // namespace

TEST_CASE("Arena with one column per cell: walls, obstacle, characters, balls, no facing") {
    const World w = smallWorld();
    FrameBuffer b(8, 5);
    Renderer().drawArena(b, b.bounds(), 1, w);
    // The facing is on the status line in this layout (text_fit_test): no arrow takes a cell.
    CHECK(b.toText() == Rows{
                            "########",
                            "#..%...#",
                            "#@....N#",
                            "#..o.*.#",
                            "########",
                        });
}

TEST_CASE("Arena with two columns per cell shows facing in the cell's second column") {
    World w = smallWorld();
    FrameBuffer b(16, 5);
    Renderer().drawArena(b, b.bounds(), 2, w);
    CHECK(b.toText() == Rows{
                            "################",
                            "##. . %%. . . ##",
                            "##@>. . . . N<##",
                            "##. . o . * . ##",
                            "################",
                        });
    w.chars[kPlayer].facing = Dir::N;
    w.chars[kNpc].facing = Dir::S;
    Renderer().drawArena(b, b.bounds(), 2, w);
    CHECK(b.rowText(2) == "##@^. . . . Nv##");
}

TEST_CASE("Arena drawn at an offset stays inside its rectangle") {
    const World w = smallWorld();
    FrameBuffer b(12, 7);
    b.fill(b.bounds(), U'~');
    Renderer().drawArena(b, {2, 1, 8, 5}, 1, w);
    CHECK(b.toText() == Rows{
                            "~~~~~~~~~~~~",
                            "~~########~~",
                            "~~#..%...#~~",
                            "~~#@....N#~~",
                            "~~#..o.*.#~~",
                            "~~########~~",
                            "~~~~~~~~~~~~",
                        });
}

TEST_CASE("Unicode glyphs: box-drawn walls, shaded obstacles, characters stay ASCII") {
    const World w = smallWorld();
    FrameBuffer b(8, 5);
    Renderer(Glyphs::makeUnicode()).drawArena(b, b.bounds(), 1, w);
    CHECK(b.toText() == Rows{
                            "┌──────┐",
                            "│··▒···│",
                            "│@····N│",
                            "│··o·*·│",
                            "└──────┘",
                        });
}

TEST_CASE("Monochrome: every kind of thing has its own glyph") {
    const Glyphs g = Glyphs::makeAscii();
    const std::vector<char32_t> all{
        g.wall, g.obstacle, g.floor, g.player, g.npc, g.playerBall, g.npcBall};
    for (std::size_t i = 0; i < all.size(); ++i) {
        for (std::size_t j = i + 1; j < all.size(); ++j) {
            CHECK(all[i] != all[j]);
        }
    }
}

TEST_CASE("Status line: score, match, clock, tick, mode, learner items, flash") {
    World w = smallWorld();
    w.chars[kPlayer].score = 3;
    w.chars[kNpc].score = 2;
    w.tick = 1234;
    w.matchTick = 10; // 1790 ticks left at 10 tps = 179 s
    Hud hud;
    hud.mode = "fsm (training)";
    hud.items = {"obs 42", "policy 3s"};
    hud.flash = "policy computed";
    FrameBuffer b(80, 2);
    Renderer().drawStatus(b, b.bounds(), w, hud);
    const std::string top = b.rowText(0);
    const std::string bottom = b.rowText(1);
    CHECK(top.rfind(" You 3 : 2 NPC | match 1 | 2:59 left | tick 1234 | NPC: fsm (training)", 0) ==
          0);
    CHECK(bottom.find("policy computed") != std::string::npos);
    CHECK(bottom.find("obs 42  policy 3s") != std::string::npos);
    CHECK(bottom.find("? help") != std::string::npos);
    CHECK((b.at(0, 0).style.attrs & dodge::ui::kReverse) != 0);

    SUBCASE("a narrow status line drops the least important items, never the score") {
        FrameBuffer n(32, 2);
        Renderer().drawStatus(n, n.bounds(), w, hud);
        const std::string t = n.rowText(0);
        CHECK(t.find("You 3 : 2 NPC") != std::string::npos);
        CHECK(t.find("2:59 left") != std::string::npos);
        CHECK(t.find("tick") == std::string::npos);
    }
    SUBCASE("the quit prompt replaces the second row") {
        hud.confirmQuit = true;
        Renderer().drawStatus(b, b.bounds(), w, hud);
        CHECK(b.rowText(1).find("Quit?") != std::string::npos);
        CHECK(b.rowText(1).find("y/n") != std::string::npos);
        CHECK(b.rowText(1).find("policy computed") == std::string::npos);
    }
}

TEST_CASE("Clock text") {
    World w = smallWorld();
    w.config.timeLimit = 1800;
    w.matchTick = 0;
    CHECK(Renderer::timeLeft(w, 10) == "3:00");
    w.matchTick = 1799;
    CHECK(Renderer::timeLeft(w, 10) == "0:01");
    w.matchTick = 1800;
    CHECK(Renderer::timeLeft(w, 10) == "0:00");
    w.config.timeLimit = 0;
    CHECK(Renderer::timeLeft(w, 10).empty());
}

TEST_CASE("The whole screen at 80x24: status on top, arena below") {
    const World w = dodge::core::makeWorld(GameConfig{});
    FrameBuffer b(80, 24);
    const dodge::ui::Layout l = Renderer().render(b, w, Hud{});
    REQUIRE(l.fits);
    CHECK(l.cellWidth == 2);
    CHECK(b.rowText(0).find("You 0 : 0 NPC") != std::string::npos);
    CHECK(b.rowText(2) == std::string(13, ' ') + std::string(54, '#') + std::string(13, ' '));
    CHECK(b.rowText(18) == b.rowText(2));
    CHECK(b.rowText(2 + 1 + w.chars[kPlayer].pos.y).find("@>") != std::string::npos);
    CHECK(b.rowText(2 + 1 + w.chars[kNpc].pos.y).find("N<") != std::string::npos);
}

TEST_CASE("Help overlay lists every key, the session's too") {
    const World w = dodge::core::makeWorld(GameConfig{});
    Hud hud;
    hud.help = true;
    hud.sessionKeys = {{"m", "cycle the NPC mode"}, {"c", "compute the policy"}};
    for (const auto& [width, height] : {std::pair{80, 24}, std::pair{32, 30}}) {
        FrameBuffer b(width, height);
        Renderer().render(b, w, hud);
        INFO(joined(b));
        for (const char* k : {"arrows",
                              "w a s d",
                              "h j k l",
                              "move",
                              "space",
                              "throw",
                              "p, ESC",
                              "pause",
                              "?",
                              "Enter",
                              "next match",
                              "q",
                              "quit",
                              "m",
                              "cycle the NPC",
                              "compute the policy"}) {
            CHECK(contains(b, k));
        }
        CHECK(b.rowText(0).find("You 0 : 0 NPC") != std::string::npos); // status not covered
    }
}

TEST_CASE("The replay's help lists the replay's keys, not the game's") {
    const World w = dodge::core::makeWorld(GameConfig{});
    Hud hud;
    hud.help = true;
    hud.gameKeys = false; // as ReplayLoop::draw sets it
    hud.sessionKeys = dodge::ui::replayKeyHelp();
    FrameBuffer b(100, 40);
    Renderer().render(b, w, hud);
    INFO(joined(b));
    for (const char* k :
         {"p, ESC", "pause", "quit", "seek to a tick", "100 ticks back", "watch: faster", "pane"}) {
        CHECK(contains(b, k));
    }
    // Neither moving, throwing and the next match (the recording plays them), nor the
    // session's keys, nor the pane's step mode (the game's only).
    for (const char* k :
         {"move one cell", "throw the way", "next match", "cycle the NPC", "step mode"}) {
        CHECK_FALSE(contains(b, k));
    }
}

TEST_CASE("Pause and match-over banners") {
    World w = dodge::core::makeWorld(GameConfig{});
    FrameBuffer b(80, 24);
    Hud hud;
    hud.paused = true;
    Renderer().render(b, w, hud);
    CHECK(contains(b, "PAUSED"));
    hud.paused = false;
    w.matchOver = true;
    w.winner = kPlayer;
    w.chars[kPlayer].score = 10;
    w.chars[kNpc].score = 7;
    hud.nextMatchIn = 4;
    Renderer().render(b, w, hud);
    CHECK(contains(b, "You win 10:7"));
    CHECK(contains(b, "press Enter for the next match (starts in 4 s)"));
    w.winner = kNpc;
    w.chars[kPlayer].score = 7;
    w.chars[kNpc].score = 10;
    Renderer().render(b, w, hud);
    CHECK(contains(b, "You lose 7:10"));
}

TEST_CASE("Too small: the message names both sizes, and absurd sizes are safe") {
    const World w = dodge::core::makeWorld(GameConfig{});
    FrameBuffer b(30, 10);
    const dodge::ui::Layout l = Renderer().render(b, w, Hud{});
    CHECK_FALSE(l.fits);
    CHECK(contains(b, "terminal too small:"));
    CHECK(contains(b, "need 32x19, have 30x10"));
    CHECK(contains(b, "q quits"));
    FrameBuffer wide(50, 10);
    Renderer().render(wide, w, Hud{});
    CHECK(contains(wide, "terminal too small: need 32x19, have 50x10"));
    for (const auto& [width, height] : {std::pair{1, 1},
                                        std::pair{4, 4},
                                        std::pair{0, 0},
                                        std::pair{1000, 3},
                                        std::pair{2, 300}}) {
        FrameBuffer t(width, height);
        Renderer().render(t, w, Hud{});
        CHECK(t.width() == width);
    }
    FrameBuffer one(1, 1);
    Renderer().render(one, w, Hud{});
    CHECK(one.toText() == Rows{"t"});
}

TEST_CASE("The NPC looks different while the FSM plays it (training) and after (issue 12)") {
    const World w = smallWorld();
    FrameBuffer b(8, 5);
    const Renderer r;
    r.drawArena(b, b.bounds(), 1, w, true);
    const dodge::ui::Cell training = b.at(6, 2);
    r.drawArena(b, b.bounds(), 1, w, false);
    const dodge::ui::Cell learned = b.at(6, 2);
    REQUIRE(training.glyph == U'N');
    REQUIRE(learned.glyph == U'N');
    CHECK(training.style != learned.style);
    // Monochrome still tells them apart: bold only once it plays what it learned.
    CHECK((learned.style.attrs & dodge::ui::kBold) != 0);
    CHECK((training.style.attrs & dodge::ui::kBold) == 0);
    // The screen follows the Hud, and the legend (intro card, ?) explains it.
    Hud hud;
    hud.npcFsm = true;
    FrameBuffer screen(80, 24);
    const dodge::ui::Layout layout = r.render(screen, w, hud);
    const int nx = layout.arena.x + layout.cellWidth * (w.chars[kNpc].pos.x + 1);
    const int ny = layout.arena.y + w.chars[kNpc].pos.y + 1;
    CHECK(screen.at(nx, ny).style == training.style);
    bool explained = false;
    for (const dodge::ui::HelpLine& l : r.legend()) {
        explained = explained || (l.keys == "N" && l.what.find("trains") != std::string::npos);
    }
    CHECK(explained);
    // The intro card at 80x24 shows that line in full.
    Hud intro;
    intro.intro = true;
    FrameBuffer card(80, 24);
    r.render(card, w, intro);
    CHECK(contains(card, "yellow while it trains, bold red once learned"));
}
