/** The debug pane: the NPC's value function, policy and visits as a heat map, the solver's
 *  status and the learning curve, drawn into a FrameBuffer rectangle. No curses here. */
#pragma once

#include "dodge/agent/debug_view.hpp"
#include "dodge/ui/frame_buffer.hpp"
#include "dodge/ui/renderer.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace dodge::ui {

/** What the pane shows besides the snapshot; filled by the loop from the session. */
struct PaneExtras {
    /** Hits on the NPC per 100 balls the player threw, oldest first; the last entry is the block
     *  in progress with `curveFill` balls (Session::hitsPer100Balls(), curveBlockFill()). */
    std::vector<int> curve;
    int curveFill = 0;
    /** The online re-solve (Session::onlineStatus()). */
    bool online = false;
    double divergence = 0;
    double threshold = 0;
    bool solving = false;
    std::int64_t policyTick = -1;
    std::int64_t solves = 0;
    double lastSolveMs = 0;
    /** Shown when the level has no policy yet, e.g. "training 120/600". */
    std::string training;
};

/** A pane command (what a key does to the pane); see paneCommand(). */
enum class PaneCommand {
    None,
    Toggle,      ///< v: show / hide the pane
    Level,       ///< z: zone level <-> ego level
    Numbers,     ///< n: numbers in the map, Q-values of the cursor's state
    Visits,      ///< V: the heat map shows visit counts instead of values
    CursorN,     ///< K (and arrows / h j k l in step mode)
    CursorE,     ///< L
    CursorS,     ///< J
    CursorW,     ///< H
    PinPlayer,   ///< P: the slice's player stands at the cursor
    Ball,        ///< t: the slice's ball / threat: live -> off -> on
    Follow,      ///< f: follow the live game again
    Step,        ///< S: enter / leave step mode (pauses the game)
    Sweep,       ///< .: one Jacobi sweep (step mode)
    Converge,    ///< G: sweep until converged (step mode)
    ResetValues, ///< 0: V = 0 (step mode)
};

/** The pane's key map: `v` and `S` always; the other keys only while the pane is open, so
 *  they never take a key from the game otherwise. */
PaneCommand paneCommand(int key, bool paneOpen);

/** Help lines for the pane's keys (the `?` overlay and docs/PLAYING.md list the same). */
std::vector<HelpLine> paneKeyHelp();

/**
 * Draws the pane into a rectangle (clipped to it: nothing outside is touched). Layout: a title
 * row; the map (blocks of bw x bh terminal cells per zone or cell, as large as fit, 1 x 1 at
 * the least, scrolled around the cursor if even that does not fit); a legend row; then status
 * lines, dropped by priority when rows run out; beside the map when that leaves the map nearly
 * as large, else below it (in columns when the pane is wide).
 *
 * Heat: shading characters (" .:-=+*%#", or " ░▒▓█" under Unicode) fill each block, so the map
 * reads in monochrome and in a text capture; with colour they are drawn in a ramp of background
 * colours (blue, magenta, red, yellow, white: dark = low, bright = high) with the glyph in the
 * same colour, so the block looks solid. Blocks of one or two columns show the arrow alone, its
 * heat in its background colour or, in monochrome, in its attribute (dim, plain, bold). Arrows
 * ^ > v < are the policy's (bold: the NPC follows it; dim: it is not confident there and the FSM
 * decides; reverse: changed in the last sweep; none: no preferred action); N is the NPC, @ the
 * slice's player, [ ] (or a reverse +) the cursor once a cursor key was pressed. The legend
 * gives the lowest and highest value (visits: count, log scale) around the ramp.
 */
class DebugPane {
public:
    DebugPane(bool unicode, bool color) : unicode_(unicode), color_(color) {}

    void draw(FrameBuffer& buf,
              Rect r,
              const agent::DebugSnapshot& snap,
              const PaneExtras& extras) const;

    /** Where draw() puts the map for this rectangle (for tests and the e2e). */
    struct Geometry {
        Rect map;       ///< the blocks (the visible part of the map)
        int blockW = 1; ///< terminal columns per entry
        int blockH = 1; ///< terminal rows per entry
        int firstX = 0; ///< map coordinates of the top-left visible entry
        int firstY = 0;
        Rect legend;         ///< one row under the map
        Rect info;           ///< status lines
        bool beside = false; ///< info beside the map (else below it)
    };
    Geometry geometry(Rect r, const agent::DebugSnapshot& snap) const;

    /** Shade level of value v in [lo, hi] on a ramp of n steps: 0 .. n-1. */
    static int level(double v, double lo, double hi, int n);
    /** The shading characters, lowest first. */
    std::u32string shades() const;
    /** The heat level of one entry (values or visits) on a ramp of n steps. */
    static int heat(const agent::ValueMap& map, const agent::MapEntry& e, bool visits, int n);
    /** A number in at most `width` columns ("-3.21", "12.3", "1.2k"). */
    static std::string compact(double v, int width);

private:
    void drawMap(FrameBuffer& buf,
                 const agent::DebugSnapshot& snap,
                 Rect where,
                 int bw,
                 int bh,
                 int firstX,
                 int firstY,
                 bool visits,
                 bool numbers) const;
    void drawLegend(FrameBuffer& buf,
                    Rect where,
                    const agent::ValueMap& map,
                    bool visits,
                    bool monoOneColumn) const;

    bool unicode_;
    bool color_;
};

} // namespace dodge::ui
