// Issue 12, item 7: texts at 80 columns are never cut inside a word (status line, messages,
// prompts, the debug pane), and in the compact layout (one column per cell) the facing arrows do
// not take a neighbouring cell.
#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/ui/debug_pane.hpp"
#include "dodge/ui/frame_buffer.hpp"
#include "dodge/ui/key_table.hpp"
#include "dodge/ui/layout.hpp"
#include "dodge/ui/renderer.hpp"

#include <algorithm>
#include <doctest/doctest.h>
#include <sstream>
#include <string>
#include <vector>

using namespace dodge;
using ui::FrameBuffer;

namespace {

std::vector<std::string> words(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string w; in >> w;) {
        out.push_back(w);
    }
    return out;
}

/** The words of rows [from, to) of the frame, in reading order. */
std::vector<std::string> frameWords(const FrameBuffer& b, int from, int to) {
    std::vector<std::string> out;
    for (int y = from; y < to; ++y) {
        for (std::string& w : words(b.rowText(y))) {
            out.push_back(std::move(w));
        }
    }
    return out;
}

/** Every word of `text` appears whole, in order, among the frame's words (of rows [from, to)). */
bool whole(const FrameBuffer& b, const std::string& text, int from, int to) {
    const std::vector<std::string> have = frameWords(b, from, to);
    std::size_t at = 0;
    for (const std::string& w : words(text)) {
        while (at < have.size() && have[at] != w) {
            ++at;
        }
        if (at == have.size()) {
            return false;
        }
        ++at;
    }
    return true;
}

std::string dump(const FrameBuffer& b) {
    std::string s;
    for (const std::string& r : b.toText()) {
        s += r + "\n";
    }
    return s;
}

core::World defaultWorld() {
    core::GameConfig g;
    core::World w = core::makeWorld(g);
    return w;
}

} // namespace

TEST_CASE("80x24: long messages and prompts on the status line wrap at words, none is cut") {
    const core::World w = defaultWorld();
    const ui::Renderer renderer(ui::Glyphs::makeUnicode());
    const std::string error = "autosave failed: writing '/home/someone/.local/share/dodgeball/"
                              "default.dbsave.tmp' failed: No space left on device";
    const std::string loaded = "loaded /home/someone/.local/share/dodgeball/default.dbsave "
                               "(22906 observations); kept the save's mistakes 0.05 (asked 0)";
    for (const std::string& flash : {error, loaded}) {
        ui::Hud hud;
        hud.mode = "fsm (training)";
        hud.items = {"obs 1234", "training 123/600", "mistakes 3%"};
        hud.flash = flash;
        FrameBuffer b(80, 24);
        renderer.render(b, w, hud);
        INFO(dump(b));
        CHECK(whole(b, flash, 1, 5));
        // The line with the score is untouched.
        CHECK(b.rowText(0).find("You 0 : 0 NPC") != std::string::npos);
    }
    ui::Hud quit;
    quit.confirmQuit = true;
    quit.prompt = "Quit? Unsaved learning will be lost (writing '/home/someone/.local/share/"
                  "dodgeball/default.dbsave.tmp' failed: Permission denied). y/n";
    FrameBuffer b(80, 24);
    renderer.render(b, w, quit);
    INFO(dump(b));
    CHECK(whole(b, quit.prompt, 1, 5));
    // A message that fits stays on its row, with the learner's items beside it.
    ui::Hud shortFlash;
    shortFlash.flash = "mode mdp";
    shortFlash.items = {"obs 12"};
    FrameBuffer s(80, 24);
    renderer.render(s, w, shortFlash);
    CHECK(s.rowText(1).find("mode mdp  obs 12") != std::string::npos);
    // Even a flash far too long for 4 rows is cut only between words, and says so.
    ui::Hud huge;
    for (int i = 0; i < 60; ++i) {
        huge.flash += "word" + std::to_string(i) + " ";
    }
    FrameBuffer h(80, 24);
    renderer.render(h, w, huge);
    const std::vector<std::string> shown = frameWords(h, 1, 5);
    REQUIRE_FALSE(shown.empty());
    CHECK(shown.back() == "...");
    for (std::size_t i = 0; i + 1 < shown.size(); ++i) {
        CHECK(shown[i] == "word" + std::to_string(i));
    }
}

TEST_CASE("wrapWords: breaks at spaces, splits only a word wider than the line") {
    using V = std::vector<std::string>;
    CHECK(ui::wrapWords("ball from E eta 2", 10) == V{"ball from", "E eta 2"});
    CHECK(ui::wrapWords("threat no live", 14) == V{"threat no live"});
    CHECK(ui::wrapWords("abcdefghij xy", 4) == V{"abcd", "efgh", "ij", "xy"});
    CHECK(ui::wrapWords("", 10).empty());
    CHECK(ui::wrapWords("one two three four", 11, 1) == V{"one two ..."});
    CHECK(ui::wrapWords("one two three four", 9, 2) == V{"one two", "three ..."});
    CHECK(ui::wrapWords("überall grün", 7) == V{"überall", "grün"});
}

/** The words of `b` made only of ASCII (the pane's text, not its map of shades). */
std::vector<std::string> textWords(const FrameBuffer& b) {
    std::vector<std::string> out;
    for (const std::string& w : frameWords(b, 0, b.height())) {
        if (std::all_of(w.begin(), w.end(), [](char c) { return c > 0; })) {
            out.push_back(w);
        }
    }
    return out;
}

TEST_CASE("80x24 debug pane: its lines wrap between words, in every slice and level") {
    core::GameConfig g;
    g.obstacles = 0;
    core::World w = core::makeWorld(g);
    w.chars[core::kPlayer].pos = {12, 7};
    w.chars[core::kNpc].pos = {22, 13};
    agent::LearningNpc npc(agent::AgentConfig{}, w.arena, 2);
    npc.computePolicy(0);
    const ui::Renderer renderer(ui::Glyphs::makeUnicode());
    ui::PaneExtras extras;
    extras.online = true;
    extras.divergence = 0.0123;
    extras.threshold = 0.02;
    extras.solving = true;
    extras.solves = 1234;
    extras.policyTick = 12345;
    extras.lastSolveMs = 13.7;
    extras.curve = {3, 5};
    extras.curveFill = 34;
    struct Case {
        bool ego;
        int ballPresses; ///< t presses: live, off, on
        bool pin;
        bool numbers;
        std::string expect; ///< whole at 80x24 (before: "threat no liv", "ball from E eta")
    };
    const std::vector<Case> cases{
        {false, 0, true, false, "@ z24 pin threat no live"},
        {false, 2, false, true, "threat ON"},
        {true, 2, true, false, "ball from E, 2 ticks"},
        {true, 0, true, true, "ball none live"},
        {true, 1, false, false, "ball none"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.expect);
        agent::DebugView view;
        if (c.ego) {
            REQUIRE(view.toggleLevel(npc));
        }
        for (int i = 0; i < c.ballPresses; ++i) {
            view.cycleBall();
        }
        if (c.pin) {
            REQUIRE(view.pinPlayer(npc, w));
        }
        if (c.numbers) {
            view.toggleNumbers();
        }
        const agent::DebugSnapshot snap = view.snapshot(npc, w);
        auto paneAt = [&](int width, int height) {
            FrameBuffer b(width, height);
            const ui::Layout layout =
                renderer.render(b, w, ui::Hud{}, true, [&](FrameBuffer& buf, const ui::Layout& l) {
                    ui::DebugPane(true, true).draw(buf, l.pane, snap, extras);
                });
            FrameBuffer pane(layout.pane.w, layout.pane.h);
            for (int y = 0; y < layout.pane.h; ++y) {
                for (int x = 0; x < layout.pane.w; ++x) {
                    pane.put(x, y, b.at(layout.pane.x + x, layout.pane.y + y).glyph);
                }
            }
            return pane;
        };
        const FrameBuffer small = paneAt(80, 24);
        REQUIRE(small.width() == 25);
        INFO(dump(small));
        CHECK(whole(small, c.expect, 0, small.height()));
        // Every word the 80x24 pane shows is a word the pane says in full on a big screen:
        // a word cut at the pane's edge ("liv", "ke") is not.
        const std::vector<std::string> big = textWords(paneAt(200, 60));
        for (const std::string& word : textWords(small)) {
            CHECK_MESSAGE(std::find(big.begin(), big.end(), word) != big.end(), word);
        }
    }
}

TEST_CASE("Compact layout: facing arrows take no neighbouring cell, the status line shows them") {
    core::GameConfig g;
    g.width = 6;
    g.height = 3;
    g.obstacles = 0;
    core::World w = core::makeWorld(g);
    w.balls.clear();
    w.chars[core::kPlayer].pos = {1, 1};
    w.chars[core::kPlayer].facing = core::Dir::E;
    w.chars[core::kNpc].pos = {4, 1};
    w.chars[core::kNpc].facing = core::Dir::W;
    const ui::Renderer renderer;
    FrameBuffer b(8, 5);
    renderer.drawArena(b, b.bounds(), 1, w);
    // Before: "#.@>.<N.#"-like rows, the arrows on the free cells beside the characters.
    CHECK(b.rowText(2) == "#.@..N.#");
    for (int y = 1; y <= 3; ++y) {
        for (int x = 1; x <= 6; ++x) {
            const char32_t c = b.at(x, y).glyph;
            const bool character = (x == 2 || x == 5) && y == 2;
            CHECK((character || c == U'.'));
        }
    }
    CHECK(renderer.facingText(w) == "facing @> N<");
    // A terminal that gives the default arena one column per cell shows the facing on top.
    const core::World big = defaultWorld();
    FrameBuffer narrow(40, 24);
    const ui::Layout layout = renderer.render(narrow, big, ui::Hud{});
    REQUIRE(layout.fits);
    REQUIRE(layout.cellWidth == 1);
    CHECK(narrow.rowText(0).find(renderer.facingText(big)) != std::string::npos);
    // With square cells the arrow sits in the character's own second column: no status item.
    FrameBuffer wide(80, 24);
    REQUIRE(renderer.render(wide, big, ui::Hud{}).cellWidth == 2);
    CHECK(wide.rowText(0).find("facing") == std::string::npos);
}

TEST_CASE("80x24: the ? overlay shows every key whole, on as many pages as it needs") {
    const core::World w = defaultWorld();
    const ui::Renderer renderer(ui::Glyphs::makeUnicode());
    ui::Hud hud;
    hud.help = true;
    // What the loop lists: the legend, the session's keys, the pane's, the watch keys.
    hud.sessionKeys = renderer.legend();
    for (const ui::HelpLine& k : ui::keyHelp(ui::KeyContext::Session)) {
        hud.sessionKeys.push_back(k);
    }
    for (const ui::HelpLine& k : ui::paneKeyHelp()) {
        hud.sessionKeys.push_back(k);
    }
    for (const ui::HelpLine& k : ui::keyHelp(ui::KeyContext::Watch)) {
        hud.sessionKeys.push_back(k);
    }
    FrameBuffer probe(80, 24);
    const int pages = ui::Renderer::helpPageCount(probe, hud);
    REQUIRE(pages >= 2); // 80x24 does not hold them all: before, the last keys fell off the box
    std::string all;
    for (int p = 0; p < pages; ++p) {
        hud.helpPage = p;
        FrameBuffer b(80, 24);
        renderer.render(b, w, hud);
        INFO(dump(b));
        // Each page is a whole box: its hint, the last line, is on the screen.
        CHECK(whole(
            b, p + 1 < pages ? "? more keys, ESC closes" : "? or ESC closes this help", 2, 24));
        all += dump(b);
    }
    FrameBuffer joinedPages(80, 24 * pages);
    {
        std::istringstream in(all);
        int y = 0;
        for (std::string row; std::getline(in, row); ++y) {
            joinedPages.text(0, y, row);
        }
    }
    std::vector<ui::HelpLine> every = ui::Renderer::builtinKeys();
    every.insert(every.end(), hud.sessionKeys.begin(), hud.sessionKeys.end());
    for (const ui::HelpLine& k : every) {
        CHECK_MESSAGE(whole(joinedPages, k.keys + " " + k.what, 0, 24 * pages), k.what);
    }
}
