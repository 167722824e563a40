/** Draws the game screen (arena, status line, overlays) into a FrameBuffer of any size. */
#pragma once

#include "dodge/core/world.hpp"
#include "dodge/ui/frame_buffer.hpp"
#include "dodge/ui/layout.hpp"

#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace dodge::ui {

/**
 * The glyph set. Monochrome-safe: every kind of thing has its own glyph, so colour only helps.
 * The Unicode set changes only walls, obstacles and floor (all single-column code points); the
 * characters and balls stay ASCII because they read best that way in every font.
 */
struct Glyphs {
    bool unicode = false;
    bool solidWalls = true; ///< fill wall cells with `wall` (ASCII) rather than a box border
    char32_t wall = U'#';
    char32_t obstacle = U'%';
    char32_t floor = U'.';
    char32_t player = U'@';
    char32_t npc = U'N';
    char32_t playerBall = U'o';
    char32_t npcBall = U'*';
    std::array<char32_t, 4> facing{U'^', U'>', U'v', U'<'}; ///< indexed by core::Dir N E S W
    BoxGlyphs border = BoxGlyphs::ascii();
    const char* dash = "-";

    static Glyphs makeAscii() { return {}; }
    static Glyphs makeUnicode();
};

/** One line of the help overlay. */
struct HelpLine {
    std::string keys;
    std::string what;
};

/** Everything the screen shows besides the world; filled by the loop each frame. */
struct Hud {
    std::string mode;                  ///< what drives the NPC (Session::modeName())
    std::vector<std::string> items;    ///< learner status items (Session::statusItems())
    std::vector<HelpLine> sessionKeys; ///< extra help lines (Session::keyHelp())
    /** The help lists the game's keys (Renderer::builtinKeys()) before sessionKeys; false: only
     *  sessionKeys (the replay, whose keys are not the game's: ui::replayKeyHelp()). */
    bool gameKeys = true;
    std::string flash; ///< a short message on the status line, "" for none
    double tps = 10.0; ///< ticks per second, to show the clock in seconds
    bool paused = false;
    bool help = false;
    int helpPage = 0;         ///< which page of the help (when it does not fit the screen at once)
    bool confirmQuit = false; ///< asking "Quit? y/n"
    std::string prompt;       ///< a question waiting for y/n (quit, X); replaces the flash
    bool intro = false;       ///< the first start's "how to play" card, until a key
    bool pressKey = false;    ///< the first match waits for a key (a start from a save)
    bool npcFsm = false;      ///< the FSM plays the NPC (training or mode fsm): its look differs
    int countdown = 0;        ///< 3, 2, 1 before the world ticks (start, next match, resume)
    int nextMatchIn = -1;     ///< seconds until the next match starts by itself
};

/**
 * Stateless drawing of one frame. Each draw* call writes only inside the rectangle it is given
 * (overlays centre on it and stay inside the buffer below the status line), so the debug pane can
 * be drawn into Layout::pane without touching anything else.
 */
class Renderer {
public:
    explicit Renderer(Glyphs glyphs = Glyphs::makeAscii()) : g_(std::move(glyphs)) {}

    /** Draws the debug pane once the arena is drawn and before any overlay (help, pause,
     *  match over), so overlays stay on top of it. */
    using PaneDrawer = std::function<void(FrameBuffer&, const Layout&)>;

    /** Clear buf and draw the whole screen for its size; returns the layout used. */
    Layout render(FrameBuffer& buf,
                  const core::World& world,
                  const Hud& hud,
                  bool paneWanted = false,
                  const PaneDrawer& pane = {}) const;

    /** The arena with its walls in r ((w + 2) * cellWidth by h + 2), facing shown per character;
     *  `npcFsm`: the FSM plays the NPC (training), which then looks plain yellow, not bold red. */
    void drawArena(FrameBuffer& buf,
                   Rect r,
                   int cellWidth,
                   const core::World& world,
                   bool npcFsm = false) const;
    /** Two rows: score, match, clock, tick and mode; then the flash, prompt and learner items.
     *  `facingInStatus` (the compact layout, one column per cell: no room for an arrow beside a
     *  character) adds "facing @> N<" to the first row. */
    void drawStatus(FrameBuffer& buf,
                    Rect r,
                    const core::World& world,
                    const Hud& hud,
                    bool facingInStatus = false) const;
    /** "facing @> N<": both characters' facing, in this glyph set. */
    std::string facingText(const core::World& world) const;
    /** A status message wider than the terminal, wrapped at words: its lines after the first
     *  (which drawStatus puts on the second row), on the rows just below the status line. */
    void drawMessageRest(FrameBuffer& buf, Rect status, const Hud& hud) const;
    /** A boxed list of every key, centred on `around`: page hud.helpPage of as many as the
     *  screen's height needs (? turns the page, see helpPageCount). */
    void drawHelp(FrameBuffer& buf, Rect around, const Hud& hud) const;
    /** How many pages the help takes on a screen of `buf`'s size (1 when it all fits). */
    static int helpPageCount(const FrameBuffer& buf, const Hud& hud);
    void drawPaused(FrameBuffer& buf, Rect around) const;
    /** "Press any key to start" (hud.pressKey) or the 3-2-1 before the world ticks. */
    void
    drawStartGate(FrameBuffer& buf, Rect around, const core::World& world, const Hud& hud) const;
    /** The first start's card: keys, the glyph legend, the throwing rule, what the NPC does. */
    void drawIntro(FrameBuffer& buf, Rect around) const;
    /** The glyph legend (the help overlay and the intro card show it), in this glyph set. */
    std::vector<HelpLine> legend() const;
    void
    drawMatchOver(FrameBuffer& buf, Rect around, const core::World& world, const Hud& hud) const;
    /** "terminal too small: need WxH, have wxh" centred on the whole buffer. */
    void drawTooSmall(FrameBuffer& buf, const Layout& layout, const Hud& hud) const;

    /** The loop's own keys, in help order (the session's follow them). */
    static std::vector<HelpLine> builtinKeys();
    /** Match time left as "m:ss" (seconds rounded up), "" when the match has no time limit. */
    static std::string timeLeft(const core::World& world, double tps);
    /** "You 3 : 2 NPC". */
    static std::string scoreText(const core::World& world);

    const Glyphs& glyphs() const { return g_; }

private:
    Glyphs g_;
};

} // namespace dodge::ui
