// Renderer: arena, status line, help, pause and match-over banners, too-small screen.
#include "dodge/ui/renderer.hpp"

#include "dodge/ui/key_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dodge::ui {

using core::Dir;
using core::kNpc;
using core::kPlayer;
using core::Vec2;

namespace {

// Colour roles. Colour only reinforces the glyphs (see Glyphs).
constexpr Style kWallStyle{Color::Cyan, Color::Default, kPlain};
constexpr Style kObstacleStyle{Color::Yellow, Color::Default, kPlain};
constexpr Style kFloorStyle{Color::Default, Color::Default, kDim};
constexpr Style kPlayerStyle{Color::Green, Color::Default, kBold};
constexpr Style kNpcStyle{Color::Red, Color::Default, kBold};
/** The NPC while the FSM plays it (training, or mode fsm): its look changes when it starts to
 *  play what it learned, so the moment training ends is seen on the NPC itself. */
constexpr Style kNpcFsmStyle{Color::Yellow, Color::Default, kPlain};
constexpr Style kPlayerBallStyle{Color::Green, Color::Default, kBold};
constexpr Style kNpcBallStyle{Color::Magenta, Color::Default, kBold};
constexpr Style kFacingStyle{Color::Default, Color::Default, kPlain};
constexpr Style kBarStyle{Color::Default, Color::Default, kReverse};
constexpr Style kBarBold{Color::Default, Color::Default, kReverse | kBold};
constexpr Style kTextStyle{};
constexpr Style kBoldStyle{Color::Default, Color::Default, kBold};
constexpr Style kFlashStyle{Color::Yellow, Color::Default, kBold};
constexpr Style kPromptStyle{Color::Red, Color::Default, kBold | kReverse};
constexpr Style kBannerStyle{Color::Default, Color::Default, kBold};
constexpr Style kHintStyle{Color::Default, Color::Default, kDim};

int columns(const std::string& s) {
    return static_cast<int>(decodeUtf8(s).size());
}

/** The first alternative that fits in `width` columns, else the last (shortest) one. */
const std::string& pick(const std::vector<std::string>& alternatives, int width) {
    for (const std::string& a : alternatives) {
        if (columns(a) <= width) {
            return a;
        }
    }
    return alternatives.back();
}

struct BannerLine {
    std::vector<std::string> alternatives; ///< longest first
    Style style;
};

/**
 * A boxed block of centred lines, centred on `around` and shifted to stay inside `area` when it
 * can; anything that still does not fit is clipped to `area`.
 */
void drawBanner(FrameBuffer& buf,
                Rect around,
                Rect area,
                const BoxGlyphs& border,
                const std::string& title,
                const std::vector<BannerLine>& lines) {
    const int maxInner = std::max(1, area.w - 4);
    std::vector<std::pair<const std::string*, Style>> chosen;
    int inner = columns(title) + 2;
    for (const BannerLine& l : lines) {
        const std::string& s = pick(l.alternatives, maxInner);
        chosen.emplace_back(&s, l.style);
        inner = std::max(inner, columns(s));
    }
    inner = std::min(inner, maxInner);
    const int w = inner + 4;
    const int h = static_cast<int>(chosen.size()) + 2;
    int x = around.x + (around.w - w) / 2;
    int y = around.y + (around.h - h) / 2;
    x = std::clamp(x, area.x, std::max(area.x, area.right() - w));
    y = std::clamp(y, area.y, std::max(area.y, area.bottom() - h));
    const Rect old = buf.clip();
    buf.setClip(intersect(area, old));
    const Rect box{x, y, w, h};
    buf.fill(box, U' ', kTextStyle);
    buf.box(box, border, kBannerStyle);
    if (!title.empty()) {
        const std::string t = " " + title + " ";
        buf.text(x + (w - columns(t)) / 2, y, t, kBannerStyle, w - 2);
    }
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        const std::string& s = *chosen[i].first;
        const int cx = x + 2 + std::max(0, (inner - columns(s)) / 2);
        buf.text(cx, y + 1 + static_cast<int>(i), s, chosen[i].second, inner);
    }
    buf.setClip(old);
}

/** Lay items out left to right with a separator; items are dropped (from the lowest priority)
 *  until the line fits. */
struct Item {
    std::string text;
    int priority; ///< 0 = always kept
};

std::string fitItems(const std::vector<Item>& items, const std::string& sep, int width) {
    std::vector<bool> keep(items.size(), true);
    auto joined = [&] {
        std::string s;
        for (std::size_t i = 0; i < items.size(); ++i) {
            if (!keep[i] || items[i].text.empty()) {
                continue;
            }
            if (!s.empty()) {
                s += sep;
            }
            s += items[i].text;
        }
        return s;
    };
    std::string s = joined();
    while (columns(s) > width) {
        int worst = -1;
        for (std::size_t i = 0; i < items.size(); ++i) {
            if (keep[i] && items[i].priority > 0 &&
                (worst < 0 ||
                 items[i].priority >= items[static_cast<std::size_t>(worst)].priority)) {
                worst = static_cast<int>(i);
            }
        }
        if (worst < 0) {
            break;
        }
        keep[static_cast<std::size_t>(worst)] = false;
        s = joined();
    }
    return s;
}

/** Rows a status message may take: the status line's second row and at most 3 more below it. */
constexpr int kMessageRows = 4;

/** The status line's message (the y/n prompt, else the flash), wrapped at words to the
 *  terminal's width: the first line goes on the second status row, the rest just below it. */
struct Message {
    std::vector<std::string> lines;
    bool prompt = false;
};

Message statusMessage(const Hud& hud, int width) {
    Message m;
    if (!hud.prompt.empty() || hud.confirmQuit) {
        m.prompt = true;
        const std::string q =
            hud.prompt.empty() ? "Quit? Unsaved learning will be lost. y/n" : hud.prompt;
        m.lines = wrapWords(q, width - 4, kMessageRows); // " text " in reverse video
    } else if (!hud.flash.empty()) {
        m.lines = wrapWords(hud.flash, width - 2, kMessageRows);
    }
    return m;
}

} // namespace

Glyphs Glyphs::makeUnicode() {
    Glyphs g;
    g.unicode = true;
    g.solidWalls = false;
    g.wall = U'\u2588';     // full block (only used if solidWalls is turned back on)
    g.obstacle = U'\u2592'; // medium shade
    g.floor = U'\u00b7';    // middle dot
    g.border = BoxGlyphs::unicode();
    g.dash = "\u2014";
    return g;
}

std::vector<HelpLine> Renderer::builtinKeys() {
    return keyHelp(KeyContext::Game);
}

std::string Renderer::timeLeft(const core::World& world, double tps) {
    if (world.config.timeLimit <= 0) {
        return "";
    }
    const std::int64_t ticks = std::max<std::int64_t>(0, world.config.timeLimit - world.matchTick);
    const double rate = tps > 0 ? tps : 10.0;
    const auto secs = static_cast<long long>(std::ceil(static_cast<double>(ticks) / rate));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%lld:%02lld", secs / 60, secs % 60);
    return buf;
}

std::string Renderer::scoreText(const core::World& world) {
    return "You " + std::to_string(world.chars[kPlayer].score) + " : " +
           std::to_string(world.chars[kNpc].score) + " NPC";
}

void Renderer::drawArena(
    FrameBuffer& buf, Rect r, int cellWidth, const core::World& world, bool npcFsm) const {
    const core::Arena& arena = world.arena;
    const int cw = std::max(1, cellWidth);
    const Rect old = buf.clip();
    buf.setClip(intersect(r, old));
    auto sx = [&](int cx) { return r.x + cw * (cx + 1); };
    auto sy = [&](int cy) { return r.y + cy + 1; };
    auto putCell = [&](Vec2 c, char32_t a, char32_t b, Style sa, Style sb) {
        buf.put(sx(c.x), sy(c.y), a, sa);
        if (cw > 1) {
            buf.put(sx(c.x) + 1, sy(c.y), b, sb);
        }
    };

    // Walls.
    if (g_.solidWalls) {
        for (int cy = -1; cy <= arena.height(); ++cy) {
            for (int cx = -1; cx <= arena.width(); ++cx) {
                if (!arena.inside({cx, cy})) {
                    putCell({cx, cy}, g_.wall, g_.wall, kWallStyle, kWallStyle);
                }
            }
        }
    } else {
        // With two columns per cell a glyph sits in the cell's first column, so the right border
        // goes one column in from the rectangle's edge: the gaps on both sides match.
        const int bw = cw * (arena.width() + 2) - (cw > 1 ? 1 : 0);
        buf.box({r.x, r.y, bw, arena.height() + 2}, g_.border, kWallStyle);
    }
    // Floor and obstacles.
    for (int cy = 0; cy < arena.height(); ++cy) {
        for (int cx = 0; cx < arena.width(); ++cx) {
            if (arena.obstacle({cx, cy})) {
                putCell({cx, cy}, g_.obstacle, g_.obstacle, kObstacleStyle, kObstacleStyle);
            } else {
                putCell({cx, cy}, g_.floor, U' ', kFloorStyle, kTextStyle);
            }
        }
    }
    // Balls, coloured and shaped by owner.
    for (const core::Ball& b : world.balls) {
        if (!arena.inside(b.pos)) {
            continue;
        }
        const bool mine = b.owner == kPlayer;
        buf.put(sx(b.pos.x),
                sy(b.pos.y),
                mine ? g_.playerBall : g_.npcBall,
                mine ? kPlayerBallStyle : kNpcBallStyle);
    }
    // Characters last, with their facing in the second column of the cell when cells are two
    // columns wide.
    for (int who : {kNpc, kPlayer}) {
        const core::Character& c = world.chars[static_cast<std::size_t>(who)];
        const Style st = who == kPlayer ? kPlayerStyle : npcFsm ? kNpcFsmStyle : kNpcStyle;
        const char32_t glyph = who == kPlayer ? g_.player : g_.npc;
        const char32_t arrow = c.facing == Dir::None
                                   ? U' '
                                   : g_.facing[static_cast<std::size_t>(core::index(c.facing))];
        Style arrowStyle = kFacingStyle;
        arrowStyle.fg = st.fg;
        if (cw > 1) {
            putCell(c.pos, glyph, arrow, st, arrowStyle);
        } else {
            // One column per cell has no room for the arrow: a neighbouring cell is not the
            // arrow's to take (it reads as something standing there), so the status line shows
            // the facing instead (drawStatus, facingInStatus).
            buf.put(sx(c.pos.x), sy(c.pos.y), glyph, st);
        }
    }
    buf.setClip(old);
}

std::string Renderer::facingText(const core::World& world) const {
    std::string s = "facing";
    for (int who : {kPlayer, kNpc}) {
        const core::Character& c = world.chars[static_cast<std::size_t>(who)];
        s += ' '; // (not " " + string: GCC 12's -O3 -Wrestrict false positive)
        s += encodeUtf8(who == kPlayer ? g_.player : g_.npc);
        if (c.facing != Dir::None) {
            s += encodeUtf8(g_.facing[static_cast<std::size_t>(core::index(c.facing))]);
        }
    }
    return s;
}

void Renderer::drawStatus(
    FrameBuffer& buf, Rect r, const core::World& world, const Hud& hud, bool facingInStatus) const {
    if (r.empty()) {
        return;
    }
    const Rect old = buf.clip();
    buf.setClip(intersect(r, old));
    // Row 1: a reverse-video bar with the game's state.
    buf.fill({r.x, r.y, r.w, 1}, U' ', kBarStyle);
    const std::string left = timeLeft(world, hud.tps);
    std::vector<Item> items{
        {scoreText(world), 0},
        {"match " + std::to_string(world.match), 3},
        {left.empty() ? "" : left + " left", 1},
        {"tick " + std::to_string(world.tick), 4},
        {hud.mode.empty() ? "" : "NPC: " + hud.mode, 2},
        {facingInStatus ? facingText(world) : "", 0},
    };
    const std::string line1 = fitItems(items, " | ", std::max(0, r.w - 2));
    buf.text(r.x + 1, r.y, line1, kBarBold, r.w - 1);

    // Row 2: the quit prompt, or the flash message and the learner's items; key hints right.
    if (r.h >= 2) {
        const int y = r.y + 1;
        std::string hint =
            hud.paused || hud.help ? "p resume  ? help  q quit" : "p pause  ? help  q quit";
        int x = r.x + 1;
        // Never cut inside a word: a message wider than the row wraps onto rows below it
        // (drawMessageRest), and the learner's items wait until it is gone.
        const Message msg = statusMessage(hud, r.w);
        if (msg.prompt) {
            x += buf.text(x, y, " " + msg.lines.front() + " ", kPromptStyle, r.w - 1);
        } else {
            if (!msg.lines.empty()) {
                x += buf.text(x, y, msg.lines.front(), kFlashStyle, r.right() - x);
                x = msg.lines.size() > 1 ? r.right() : x + 2;
            }
            std::vector<Item> learner;
            for (std::size_t i = 0; i < hud.items.size(); ++i) {
                learner.push_back({hud.items[i], static_cast<int>(i) + 1});
            }
            const int hintRoom = columns(hint) + 2;
            const int room = r.right() - x - hintRoom;
            if (!learner.empty() && room > 0) {
                const std::string s = fitItems(learner, "  ", room);
                if (columns(s) <= room) {
                    x += buf.text(x, y, s, kTextStyle, room);
                }
            }
        }
        const int hx = r.right() - 1 - columns(hint);
        if (hx >= x + 1) {
            buf.text(hx, y, hint, kHintStyle);
        }
    }
    buf.setClip(old);
}

void Renderer::drawMessageRest(FrameBuffer& buf, Rect status, const Hud& hud) const {
    const Message msg = statusMessage(hud, status.w);
    const Style style = msg.prompt ? kPromptStyle : kFlashStyle;
    for (std::size_t i = 1; i < msg.lines.size(); ++i) {
        const int y = status.y + kStatusRows - 1 + static_cast<int>(i);
        if (y >= buf.height()) {
            break;
        }
        buf.fill({status.x, y, status.w, 1}, U' ', kTextStyle);
        const std::string text = msg.prompt ? " " + msg.lines[i] + " " : msg.lines[i];
        buf.text(status.x + 1, y, text, style, status.w - 1);
    }
}

namespace {

/** The help overlay's pages: every key's line(s), as many per page as fit `usable`'s height. */
std::vector<std::vector<BannerLine>> helpPages(const std::vector<HelpLine>& keys, Rect usable) {
    int keyW = 0;
    int whatW = 0;
    for (const HelpLine& k : keys) {
        keyW = std::max(keyW, columns(k.keys));
        whatW = std::max(whatW, columns(k.what));
    }
    std::vector<BannerLine> lines;
    const bool wide = keyW + 2 + whatW + 4 <= usable.w;
    for (const HelpLine& k : keys) {
        if (wide) {
            std::string s = k.keys;
            s.append(static_cast<std::size_t>(keyW - columns(k.keys) + 2), ' ');
            s += k.what;
            s.append(static_cast<std::size_t>(keyW + 2 + whatW - columns(s)), ' ');
            lines.push_back({{s}, kTextStyle});
        } else {
            lines.push_back({{k.keys}, kBoldStyle});
            lines.push_back({{"  " + k.what}, kTextStyle});
        }
    }
    // Rows for keys: the box's two borders and the blank line and hint below them are not.
    int per = std::max(1, usable.h - 4);
    if (!wide) {
        per = std::max(2, per - per % 2); // a key and its line stay on one page
    }
    std::vector<std::vector<BannerLine>> pages;
    for (std::size_t at = 0; at < lines.size(); at += static_cast<std::size_t>(per)) {
        const std::size_t end = std::min(lines.size(), at + static_cast<std::size_t>(per));
        pages.emplace_back(lines.begin() + static_cast<std::ptrdiff_t>(at),
                           lines.begin() + static_cast<std::ptrdiff_t>(end));
    }
    if (pages.empty()) {
        pages.emplace_back();
    }
    for (std::size_t p = 0; p < pages.size(); ++p) {
        pages[p].push_back({{"", ""}, kTextStyle});
        const std::string of =
            " (" + std::to_string(p + 1) + "/" + std::to_string(pages.size()) + ")";
        if (p + 1 < pages.size()) {
            pages[p].push_back({{"? more keys, ESC closes" + of, "? more" + of}, kHintStyle});
        } else {
            pages[p].push_back(
                {{"? or ESC closes this help" + (pages.size() > 1 ? of : ""), "? closes"},
                 kHintStyle});
        }
    }
    return pages;
}

Rect overlayArea(const FrameBuffer& buf) {
    const Rect area =
        intersect(buf.clip(), {0, kStatusRows, buf.width(), buf.height() - kStatusRows});
    return area.empty() ? buf.clip() : area;
}

} // namespace

int Renderer::helpPageCount(const FrameBuffer& buf, const Hud& hud) {
    std::vector<HelpLine> keys = hud.gameKeys ? builtinKeys() : std::vector<HelpLine>{};
    keys.insert(keys.end(), hud.sessionKeys.begin(), hud.sessionKeys.end());
    return static_cast<int>(helpPages(keys, overlayArea(buf)).size());
}

void Renderer::drawHelp(FrameBuffer& buf, Rect around, const Hud& hud) const {
    std::vector<HelpLine> keys = hud.gameKeys ? builtinKeys() : std::vector<HelpLine>{};
    keys.insert(keys.end(), hud.sessionKeys.begin(), hud.sessionKeys.end());
    const Rect usable = overlayArea(buf);
    const std::vector<std::vector<BannerLine>> pages = helpPages(keys, usable);
    const auto page =
        static_cast<std::size_t>(std::clamp(hud.helpPage, 0, static_cast<int>(pages.size()) - 1));
    drawBanner(buf, around, usable, g_.border, "Keys", pages[page]);
}

std::vector<HelpLine> Renderer::legend() const {
    auto glyph = [](char32_t c) { return encodeUtf8(c); };
    return {
        {glyph(g_.player) + " " + glyph(g_.npc),
         "you, the NPC; the arrow beside one is its facing"},
        {glyph(g_.npc), "yellow while it trains, bold red once learned"},
        {glyph(g_.playerBall) + " " + glyph(g_.npcBall), "your ball, the NPC's ball"},
        g_.unicode
            ? HelpLine{encodeUtf8(g_.obstacle), "obstacle (the frame is the wall)"}
            : HelpLine{encodeUtf8(g_.obstacle) + " " + encodeUtf8(g_.wall), "obstacle, wall"},
    };
}

void Renderer::drawIntro(FrameBuffer& buf, Rect around) const {
    const Rect area =
        intersect(buf.clip(), {0, kStatusRows, buf.width(), buf.height() - kStatusRows});
    std::vector<BannerLine> lines{
        {{"Move: arrows, WASD or hjkl.  Throw: space.", "Move: arrows/WASD/hjkl", "Move: arrows"},
         kTextStyle},
        {{"A throw goes the way you face; so do the NPC's,",
          "Throws go the way one faces,",
          "Throw: the way you face"},
         kTextStyle},
        {{"and it waits ~0.3 s to react, like you.", "for you and the NPC alike."}, kTextStyle},
    };
    for (const HelpLine& l : legend()) {
        lines.push_back({{l.keys + "  " + l.what, l.keys}, kTextStyle});
    }
    lines.push_back({{"The NPC trains for a minute (FSM) while it watches",
                      "The NPC trains a minute,",
                      "NPC: trains, then"},
                     kTextStyle});
    lines.push_back({{"you, then plays what it learned.", "then plays what it learned.", "learns"},
                     kTextStyle});
    lines.push_back(
        {{"p pause  ? help (keys, legend)  q quit", "p pause ? help q quit"}, kHintStyle});
    lines.push_back({{"Press any key to start", "any key starts"}, kBannerStyle});
    drawBanner(buf, around, area.empty() ? buf.clip() : area, g_.border, "How to play", lines);
}

void Renderer::drawPaused(FrameBuffer& buf, Rect around) const {
    const Rect area =
        intersect(buf.clip(), {0, kStatusRows, buf.width(), buf.height() - kStatusRows});
    drawBanner(buf,
               around,
               area.empty() ? buf.clip() : area,
               g_.border,
               "",
               {{{"PAUSED"}, kBannerStyle},
                {{"p or ESC resumes, ? help, q quits", "p resumes"}, kTextStyle}});
}

void Renderer::drawStartGate(FrameBuffer& buf,
                             Rect around,
                             const core::World& world,
                             const Hud& hud) const {
    const Rect area =
        intersect(buf.clip(), {0, kStatusRows, buf.width(), buf.height() - kStatusRows});
    std::vector<BannerLine> lines;
    if (hud.pressKey) {
        lines.push_back({{"Press any key to start", "any key starts"}, kBannerStyle});
        lines.push_back({{"q quits"}, kHintStyle});
    } else {
        lines.push_back({{"get ready: " + std::to_string(hud.countdown)}, kBannerStyle});
    }
    drawBanner(buf,
               around,
               area.empty() ? buf.clip() : area,
               g_.border,
               "Match " + std::to_string(world.match),
               lines);
}

void Renderer::drawMatchOver(FrameBuffer& buf,
                             Rect around,
                             const core::World& world,
                             const Hud& hud) const {
    const int you = world.chars[kPlayer].score;
    const int npc = world.chars[kNpc].score;
    const std::string score = std::to_string(you) + ":" + std::to_string(npc);
    const std::string result = world.winner == kPlayer ? "You win " + score
                               : world.winner == kNpc  ? "You lose " + score
                                                       : "Draw " + score;
    std::string when;
    if (hud.nextMatchIn >= 0) {
        when = " (starts in " + std::to_string(hud.nextMatchIn) + " s)";
    }
    const Rect area =
        intersect(buf.clip(), {0, kStatusRows, buf.width(), buf.height() - kStatusRows});
    drawBanner(
        buf,
        around,
        area.empty() ? buf.clip() : area,
        g_.border,
        "Match " + std::to_string(world.match) + " over",
        {{{result}, kBannerStyle},
         {{"press Enter for the next match" + when, "Enter: next match" + when, "Enter: next"},
          kTextStyle}});
}

void Renderer::drawTooSmall(FrameBuffer& buf, const Layout& layout, const Hud& hud) const {
    const std::string need = "need " + std::to_string(layout.minWidth) + "x" +
                             std::to_string(layout.minHeight) + ", have " +
                             std::to_string(buf.width()) + "x" + std::to_string(buf.height());
    std::vector<std::string> lines;
    const std::string one = "terminal too small: " + need;
    if (columns(one) <= buf.width()) {
        lines.push_back(one);
    } else {
        lines.push_back("terminal too small:");
        lines.push_back(need);
    }
    lines.push_back(hud.confirmQuit ? "Quit? y/n" : "game paused; q quits");
    const int top = std::max(0, (buf.height() - static_cast<int>(lines.size())) / 2);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const int x = std::max(0, (buf.width() - columns(lines[i])) / 2);
        const Style st =
            i + 1 == lines.size() ? (hud.confirmQuit ? kPromptStyle : kHintStyle) : kBoldStyle;
        buf.text(x, top + static_cast<int>(i), lines[i], st);
    }
}

Layout Renderer::render(FrameBuffer& buf,
                        const core::World& world,
                        const Hud& hud,
                        bool paneWanted,
                        const PaneDrawer& pane) const {
    buf.resetClip();
    buf.clear();
    const Layout layout = computeLayout(
        buf.width(), buf.height(), world.arena.width(), world.arena.height(), paneWanted);
    if (!layout.fits) {
        drawTooSmall(buf, layout, hud);
        return layout;
    }
    drawStatus(buf, layout.status, world, hud, layout.cellWidth < 2);
    drawArena(buf, layout.arena, layout.cellWidth, world, hud.npcFsm);
    if (pane) {
        pane(buf, layout);
    }
    if (hud.intro) {
        drawIntro(buf, layout.arena);
    } else if (hud.help) {
        drawHelp(buf, layout.arena, hud);
    } else if (world.matchOver) {
        drawMatchOver(buf, layout.arena, world, hud);
    } else if (hud.paused) {
        drawPaused(buf, layout.arena);
    } else if (hud.pressKey || hud.countdown > 0) {
        drawStartGate(buf, layout.arena, world, hud);
    }
    drawMessageRest(buf, layout.status, hud);
    return layout;
}

} // namespace dodge::ui
