// DebugPane: the heat map, arrows, legend, status lines and learning curve, drawn into a plain
// FrameBuffer without a terminal; the pane's keys; the pane beside the arena on a full screen.
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/ui/debug_pane.hpp"
#include "dodge/ui/key_map.hpp"
#include "dodge/ui/layout.hpp"
#include "dodge/ui/renderer.hpp"
#include "support/zone_teaching.hpp"

#include <algorithm>
#include <doctest/doctest.h>
#include <string>

using namespace dodge;
using agent::DebugView;
using core::Dir;
using ui::DebugPane;
using ui::FrameBuffer;
using ui::PaneCommand;
using ui::Rect;

namespace {

constexpr int kGood = 0; ///< the zone the reward is in: (0, 0)

/** The default 25 x 15 arena without obstacles, the player in zone 12 (the centre), the NPC in
 *  zone 24 (bottom right). */
core::World world25x15() {
    core::GameConfig g;
    g.obstacles = 0;
    core::World w = core::makeWorld(g);
    w.chars[core::kPlayer].pos = {12, 7};
    w.chars[core::kNpc].pos = {22, 13};
    w.balls.clear();
    return w;
}

agent::AgentConfig paperConfig() {
    agent::AgentConfig c;
    c.state = agent::StateKind::Paper;
    return c;
}

/** teachZones() into the NPC's zone level, the reward in kGood. */
void teach(agent::LearningNpc& npc, int playerZone) {
    test::teachZones(npc.zoneLevel().experience(), npc.zoneEncoder(), playerZone, kGood);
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

char32_t arrowChar(Dir d) {
    constexpr char32_t arrows[] = {U'^', U'>', U'v', U'<'};
    return arrows[static_cast<std::size_t>(core::index(d))];
}

/** Index of a glyph in the shading ramp, -1 when it is not a shade. */
int shadeIndex(const DebugPane& pane, char32_t g) {
    const std::u32string s = pane.shades();
    const std::size_t i = s.find(g);
    return i == std::u32string::npos ? -1 : static_cast<int>(i);
}

struct Fixture {
    core::World world = world25x15();
    agent::LearningNpc npc{paperConfig(), world.arena, 1};
    DebugView view;
    Fixture() { teach(npc, 12); }
};

} // namespace

TEST_CASE("Pane keys: v and S always, the rest only while the pane is open, none is a game key") {
    CHECK(ui::paneCommand('v', false) == PaneCommand::Toggle);
    CHECK(ui::paneCommand('S', false) == PaneCommand::Step);
    CHECK(ui::paneCommand('z', false) == PaneCommand::None);
    CHECK(ui::paneCommand('.', false) == PaneCommand::None);
    const std::string keys = "zn VHJKLPtf.G0vS";
    for (char k : keys) {
        if (k == ' ') {
            continue;
        }
        INFO("key " << k);
        CHECK(ui::paneCommand(k, true) != PaneCommand::None);
        // Movement, throw, pause, help, quit and Enter keep their meaning.
        CHECK(ui::mapKey(k).action == ui::Action::Other);
    }
    CHECK(ui::paneCommand('H', true) == PaneCommand::CursorW);
    CHECK(ui::paneCommand('J', true) == PaneCommand::CursorS);
    CHECK(ui::paneCommand('K', true) == PaneCommand::CursorN);
    CHECK(ui::paneCommand('L', true) == PaneCommand::CursorE);
    // The session's keys are not taken.
    for (int k : {'1', '2', '3', '4', 'm', 'c', 'X', '+', '-', 'h', 'j', 'k', 'l', 'q', 'p'}) {
        CHECK(ui::paneCommand(k, true) == PaneCommand::None);
    }
    // The help lists every key.
    std::string help;
    for (const ui::HelpLine& l : ui::paneKeyHelp()) {
        help += l.keys + " ";
        CHECK(l.what.size() <= 50); // the help box stays one line per key at 80 columns
    }
    for (const char* k : {"v", "z", "n", "V", "H J K L", "t", "f", "S", ".", "G", "0"}) {
        CHECK(help.find(k) != std::string::npos);
    }
}

TEST_CASE("Zone heat map at 80x24: shading ranks zones by value, arrows are the policy's") {
    Fixture f;
    f.npc.computePolicy(0);
    const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
    const DebugPane pane(false, false);
    FrameBuffer buf(25, 22);
    pane.draw(buf, buf.bounds(), snap, {});
    const DebugPane::Geometry g = pane.geometry(buf.bounds(), snap);
    REQUIRE(g.blockW == 5);
    REQUIRE(g.blockH == 2);
    CHECK_FALSE(g.beside);
    CHECK(g.map == Rect{0, 1, 25, 10});

    const agent::ZoneGrid& zones = f.npc.zoneEncoder().zones();
    int shadeAt[25];
    for (int z = 0; z < 25; ++z) {
        const int bx = g.map.x + zones.zx(z) * g.blockW;
        const int by = g.map.y + zones.zy(z) * g.blockH;
        shadeAt[z] = shadeIndex(pane, buf.at(bx + 1, by + 1).glyph);
        REQUIRE(shadeAt[z] >= 0);
        // The arrow sits in the middle of the block's first row and is the NPC's action.
        const agent::MapEntry& e = snap.map.at(zones.zx(z), zones.zy(z));
        REQUIRE(e.arrow != Dir::None);
        CHECK(e.arrow == f.npc.zoneLevel().act(e.state, true));
        CHECK(buf.at(bx + 2, by).glyph == arrowChar(e.arrow));
        CHECK(buf.at(bx + 2, by).style.attrs == ui::kBold); // sure: the NPC follows it
    }
    // Darker shading never means a better zone: shade order follows distance to the good zone.
    for (int a = 0; a < 25; ++a) {
        for (int b = 0; b < 25; ++b) {
            if (zones.zoneDistance(a, kGood) < zones.zoneDistance(b, kGood)) {
                CHECK(shadeAt[a] >= shadeAt[b]);
            }
        }
    }
    const int top = static_cast<int>(pane.shades().size()) - 1;
    CHECK(shadeAt[kGood] == top);
    CHECK(shadeAt[24] == 0);
    // NPC and player marked.
    CHECK(buf.at(g.map.x + 4 * 5, g.map.y + 4 * 2).glyph == U'N');
    CHECK(buf.at(g.map.x + 2 * 5 + 4, g.map.y + 2 * 2).glyph == U'@');
    // Monochrome legend: min, the ramp in brackets, max.
    const std::string legend = buf.rowText(g.legend.y);
    CHECK(legend.find("[ .:-=+*%#]") != std::string::npos);
    CHECK(legend.find(DebugPane::compact(snap.map.minValue, 5)) != std::string::npos);
    CHECK(legend.find(DebugPane::compact(snap.map.maxValue, 5)) != std::string::npos);
    // Status: the last solve.
    CHECK(contains(buf, "sweep " + std::to_string(snap.solver.sweeps)));
    CHECK(contains(buf, "converged"));
    CHECK(contains(buf, "|V-V*|<3.8e-5")); // the paper's solve: the max norm and its bound
    CHECK(contains(buf, "  res "));
    CHECK(contains(buf, "value zone 5x5"));
    CHECK(contains(buf, "live"));
}

TEST_CASE("Status: a background solve shows its span and the policy's bound, not the paper's") {
    Fixture f;
    agent::MdpLevel& level = f.npc.zoneLevel();
    // What the background worker installs: solvePolicy, stopped by the span rule.
    level.setSolved(agent::solveExperience(
        level.experience(), level.humanActions(), f.npc.config(), true, nullptr, 0));
    const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
    REQUIRE(snap.solver.available);
    CHECK(snap.solver.stopRule == learning::StopRule::Span);
    CHECK(snap.solver.bound == f.npc.config().epsilon); // the policy's loss, not 2 eps g / (1-g)
    FrameBuffer buf(25, 22);
    DebugPane(false, false).draw(buf, buf.bounds(), snap, {});
    CHECK(contains(buf, "  span "));
    CHECK(contains(buf, "loss<1e-6"));
    CHECK_FALSE(contains(buf, "|V-V*|"));
    CHECK_FALSE(contains(buf, "  res "));
}

TEST_CASE("Colour: a background ramp, dark for low values and bright for high") {
    Fixture f;
    f.npc.computePolicy(0);
    const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
    const DebugPane pane(true, true);
    FrameBuffer buf(25, 22);
    pane.draw(buf, buf.bounds(), snap, {});
    const DebugPane::Geometry g = pane.geometry(buf.bounds(), snap);
    CHECK(buf.at(g.map.x + 1, g.map.y + 1).style.bg == ui::Color::White);                // zone 0
    CHECK(buf.at(g.map.x + 4 * 5 + 1, g.map.y + 4 * 2 + 1).style.bg == ui::Color::Blue); // 24
    // The arrow is readable on its background.
    const ui::Cell arrow = buf.at(g.map.x + 2, g.map.y);
    CHECK(arrow.style.bg == ui::Color::White);
    CHECK(arrow.style.fg == ui::Color::Black);
}

TEST_CASE("Before a policy: the visits heat map, no arrows, a hint") {
    Fixture f;
    const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
    ui::PaneExtras extras;
    extras.training = "train 12/600";
    FrameBuffer buf(25, 22);
    DebugPane(false, false).draw(buf, buf.bounds(), snap, extras);
    CHECK(contains(buf, "visits zone 5x5"));
    CHECK(contains(buf, "no policy: train 12/600"));
    CHECK_FALSE(contains(buf, "^"));
    CHECK_FALSE(contains(buf, "<"));
}

TEST_CASE("Step mode: the sweep counter is k after k sweeps and the map shows the solver's V_k") {
    Fixture f;
    const learning::Experience ex = test::taughtZones(f.npc, 12, kGood);
    learning::ValueIteration reference(
        learning::LaplaceModel(ex, 1.0 / static_cast<double>(ex.stateCount())),
        learning::meanRewards(ex),
        test::configSettings(f.npc.config()));
    f.view.enterStep(f.npc);
    const DebugPane pane(false, false);
    FrameBuffer buf(25, 22);
    pane.draw(buf, buf.bounds(), f.view.snapshot(f.npc, f.world), {});
    CHECK(contains(buf, "sweep 0"));
    CHECK(contains(buf, "STEP"));

    bool sawChanged = false;
    bool sawUnchanged = false;
    for (int k = 1; k <= 8; ++k) {
        f.view.stepOnce();
        reference.step();
        const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
        pane.draw(buf, buf.bounds(), snap, {});
        INFO("sweep " << k);
        CHECK(contains(buf, "sweep " + std::to_string(k) + " "));
        const DebugPane::Geometry g = pane.geometry(buf.bounds(), snap);
        for (int y = 0; y < 5; ++y) {
            for (int x = 0; x < 5; ++x) {
                const agent::MapEntry& e = snap.map.at(x, y);
                CHECK(e.value == reference.values()[e.state]);
                if (e.arrow == Dir::None) {
                    continue;
                }
                const ui::Cell c = buf.at(g.map.x + x * 5 + 2, g.map.y + y * 2);
                CHECK(c.glyph == arrowChar(e.arrow));
                // Changed arrows are highlighted (reverse video), the others are not.
                CHECK(((c.style.attrs & ui::kReverse) != 0) == e.changed);
                sawChanged = sawChanged || e.changed;
                sawUnchanged = sawUnchanged || !e.changed;
            }
        }
    }
    CHECK(sawChanged);
    CHECK(sawUnchanged);
    // The residuals of the last sweeps are listed, the newest last.
    const std::vector<std::string> rows = buf.toText();
    std::string last;
    std::string history;
    for (const std::string& row : rows) {
        if (row.rfind("sweep 8  res ", 0) == 0) {
            last = row.substr(13, row.find(' ', 13) - 13);
        }
        if (row.rfind("res ", 0) == 0) {
            history = row.substr(0, row.find_last_not_of(' ') + 1);
        }
    }
    REQUIRE_FALSE(last.empty());
    CHECK(std::stod(last) == doctest::Approx(reference.residual()).epsilon(0.05));
    REQUIRE(history.size() > last.size());
    CHECK(history.substr(history.size() - last.size()) == last);
    CHECK(std::count(history.begin(), history.end(), ' ') >= 2); // several sweeps listed
    f.view.stepToConvergence();
    pane.draw(buf, buf.bounds(), f.view.snapshot(f.npc, f.world), {});
    CHECK(contains(buf, "converged"));
    f.view.resetStep();
    pane.draw(buf, buf.bounds(), f.view.snapshot(f.npc, f.world), {});
    CHECK(contains(buf, "sweep 0"));
}

TEST_CASE("The pane writes only inside its rectangle, whatever its size") {
    Fixture f;
    f.npc.computePolicy(0);
    f.view.toggleNumbers();
    const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
    for (const Rect r : {Rect{55, 2, 25, 22},
                         Rect{3, 4, 10, 5},
                         Rect{0, 0, 1, 1},
                         Rect{70, 20, 30, 9},
                         Rect{1, 1, 0, 0},
                         Rect{50, 2, 30, 22}}) {
        FrameBuffer buf(80, 24);
        buf.fill(buf.bounds(), U'x');
        DebugPane(true, true).draw(buf, r, snap, {});
        for (int y = 0; y < 24; ++y) {
            for (int x = 0; x < 80; ++x) {
                if (!r.contains(x, y)) {
                    INFO("rect " << r.x << "," << r.y << " " << r.w << "x" << r.h << " at " << x
                                 << "," << y);
                    REQUIRE(buf.at(x, y).glyph == U'x');
                }
            }
        }
    }
}

TEST_CASE("On the full 80x24 and 160x48 screens the pane leaves the arena and status line alone") {
    Fixture f;
    f.npc.computePolicy(0);
    const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
    const ui::Renderer renderer(ui::Glyphs::makeUnicode());
    const ui::Hud hud;
    for (auto [w, h] : {std::pair{80, 24}, std::pair{160, 48}}) {
        INFO(w << "x" << h);
        FrameBuffer plain(w, h);
        const ui::Layout layout = renderer.render(plain, f.world, hud, true);
        REQUIRE(layout.fits);
        REQUIRE_FALSE(layout.pane.empty());
        FrameBuffer withPane(w, h);
        renderer.render(withPane, f.world, hud, true, [&](FrameBuffer& b, const ui::Layout& l) {
            DebugPane(true, true).draw(b, l.pane, snap, {});
        });
        CHECK(withPane.rowText(layout.pane.y).find("value zone 5x5") != std::string::npos);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (!layout.pane.contains(x, y)) {
                    REQUIRE(withPane.at(x, y) == plain.at(x, y));
                }
            }
        }
    }
}

TEST_CASE("Sizes: the ego map fits 80x24 at one column per cell, a big pane gets big blocks") {
    core::World w = world25x15();
    agent::LearningNpc npc(agent::AgentConfig{}, w.arena, 2);
    DebugView view;
    REQUIRE(view.toggleLevel(npc));
    const DebugPane pane(true, false);
    agent::DebugSnapshot snap = view.snapshot(npc, w);
    DebugPane::Geometry g = pane.geometry({55, 2, 25, 22}, snap);
    CHECK(g.blockW == 1);
    CHECK(g.blockH == 1);
    CHECK(g.map == Rect{55, 3, 25, 15});
    CHECK(g.info.h >= 4);
    FrameBuffer buf(80, 24);
    pane.draw(buf, {55, 2, 25, 22}, snap, {});
    CHECK(buf.at(55 + 22, 3 + 13).glyph == U'N');
    CHECK(buf.at(55 + 12, 3 + 7).glyph == U'@');

    // 160x48: the ego map below the title at 4 x 2 per cell, the status in columns under it.
    g = pane.geometry({55, 2, 105, 46}, snap);
    CHECK(g.blockW == 4);
    CHECK(g.blockH == 2);
    CHECK_FALSE(g.beside);
    CHECK(g.map.w == 100);
    CHECK(g.map.h == 30);

    // 160x48, zone level: big blocks with the status beside them.
    view.toggleLevel(npc);
    snap = view.snapshot(npc, w);
    g = pane.geometry({55, 2, 105, 46}, snap);
    CHECK(g.beside);
    CHECK(g.blockW >= 10);
    CHECK(g.blockH >= 4);
    CHECK(g.map.right() < g.info.x);
    CHECK(g.info.right() <= 160);

    // A map larger than the pane shows the part around the cursor (here: on the NPC).
    view.toggleLevel(npc);
    snap = view.snapshot(npc, w);
    g = pane.geometry({0, 0, 12, 10}, snap);
    CHECK(g.blockW == 1);
    CHECK(g.map.w == 12);
    CHECK(g.firstX + g.map.w <= 25);
}

TEST_CASE("Numbers and Q-values on demand, the learning curve as bars") {
    Fixture f;
    f.npc.computePolicy(0);
    f.view.toggleNumbers();
    const agent::DebugSnapshot snap = f.view.snapshot(f.npc, f.world);
    ui::PaneExtras extras;
    extras.curve = {60, 40, 20, 10, 3};
    extras.curveFill = 50; // the block in progress: 3 hits in 50 balls = 6 per 100
    const DebugPane pane(true, false);
    FrameBuffer buf(25, 22);
    pane.draw(buf, buf.bounds(), snap, extras);
    const DebugPane::Geometry g = pane.geometry(buf.bounds(), snap);
    // The value of zone 0 is written in its block's second row.
    CHECK(buf.rowText(g.map.y + 1).find(DebugPane::compact(snap.map.at(0, 0).value, 4)) !=
          std::string::npos);
    CHECK(contains(buf, "cursor z24"));
    CHECK(contains(buf, "Q^"));
    // The sparkline: five bars, highest first, ending with the block in progress (6).
    const std::string all = joined(buf);
    const std::size_t at = all.find("hits/100 ");
    REQUIRE(at != std::string::npos);
    const std::u32string row = ui::decodeUtf8(all.substr(at + 9, 40));
    CHECK(row.substr(0, 5) == U"\u2588\u2585\u2583\u2581\u2581");
    CHECK(ui::encodeUtf8(row[6]) == "6");
}

TEST_CASE("The pane says whose observations it counts and what D is (issue 12, item 7)") {
    Fixture f;
    f.npc.computePolicy(0);
    ui::PaneExtras extras;
    extras.online = true;
    extras.divergence = 0.004;
    extras.threshold = 0.02;
    FrameBuffer buf(30, 40);
    DebugPane(false, false).draw(buf, buf.bounds(), f.view.snapshot(f.npc, f.world), extras);
    // The level's own count, labelled: the status line's `obs` is the sum over the levels.
    CHECK(
        contains(buf, "zone obs " + std::to_string(f.npc.zoneLevel().experience().recordCount())));
    CHECK(contains(buf, "D 0.004/0.02"));
    CHECK(contains(buf, "D: model change/re-solve"));
    // Offline (no background solver): no D, so no legend for it.
    FrameBuffer quiet(30, 40);
    DebugPane(false, false).draw(quiet, quiet.bounds(), f.view.snapshot(f.npc, f.world), {});
    CHECK_FALSE(contains(quiet, "D: model change"));
}
