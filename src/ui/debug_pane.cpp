// The debug pane: heat map with arrows, legend, solver status and the learning curve.
#include "dodge/ui/debug_pane.hpp"

#include "dodge/ui/key_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dodge::ui {

using agent::BallSlice;
using agent::DebugSnapshot;
using agent::MapEntry;
using agent::ValueMap;
using agent::ViewLevel;
using core::Dir;

namespace {

constexpr Style kText{};
constexpr Style kDimText{Color::Default, Color::Default, kDim};
constexpr Style kBoldText{Color::Default, Color::Default, kBold};
constexpr Style kTitle{Color::Default, Color::Default, kReverse | kBold};
constexpr Style kStepTitle{Color::Yellow, Color::Default, kReverse | kBold};
constexpr Style kGood{Color::Green, Color::Default, kBold};
constexpr Style kWarn{Color::Yellow, Color::Default, kBold};

/** The colour ramp, dark (low) to bright (high), and a readable glyph colour on each. */
constexpr Color kRamp[] = {Color::Blue, Color::Magenta, Color::Red, Color::Yellow, Color::White};
constexpr int kRampSteps = 5;
constexpr Color kOnRamp[] = {Color::White, Color::White, Color::White, Color::Black, Color::Black};

constexpr char32_t kArrows[] = {U'^', U'>', U'v', U'<'};

constexpr int kMaxBlockW = 14;
constexpr int kMaxBlockH = 5;
constexpr int kMinInfoRows = 6;
constexpr int kTightInfoRows = 3;
constexpr int kInfoColumnMin = 28;
constexpr int kInfoColumnMax = 40;
constexpr int kChartMaxRows = 7;

int columns(const std::string& s) {
    return static_cast<int>(decodeUtf8(s).size());
}

std::string format(const char* fmt, double v) {
    char buf[48];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

/** Two significant digits, e.g. 0.52, 1.2e-5; "inf" for infinity. */
std::string sig2(double v) {
    if (std::isinf(v)) {
        return v > 0 ? "inf" : "-inf";
    }
    std::string s = format("%.2g", v);
    const std::size_t e = s.find('e');
    if (e != std::string::npos) {
        std::size_t d = e + 1;
        if (d < s.size() && (s[d] == '-' || s[d] == '+')) {
            if (s[d] == '+') {
                s.erase(d, 1);
            } else {
                ++d;
            }
        }
        while (d + 1 < s.size() && s[d] == '0') {
            s.erase(d, 1);
        }
    }
    return s;
}

/** A count: an integer when it is one ("17"), else compact. */
std::string count(double v, int width) {
    if (std::abs(v - std::round(v)) < 1e-9 && std::abs(v) < 1e15) {
        const std::string s = format("%.0f", v);
        if (static_cast<int>(s.size()) <= width) {
            return s;
        }
    }
    return DebugPane::compact(v, width);
}

char32_t arrowGlyph(Dir d) {
    return d == Dir::None ? U' ' : kArrows[static_cast<std::size_t>(core::index(d))];
}

struct Span {
    std::string text;
    Style style;
};

/** One status line: spans left to right, and how much it matters (0 = most). */
struct Line {
    std::vector<Span> spans;
    int priority = 0;
};

Line line(int priority, std::initializer_list<Span> spans) {
    return {spans, priority};
}

/**
 * A line wider than `width` columns as several, broken between items (two spaces) or else words,
 * never inside a word (only a word wider than the whole column is split); each piece keeps the
 * spans' styles and the line's priority.
 */
std::vector<Line> wrapLine(const Line& l, int width) {
    std::u32string chars;
    std::vector<Style> styles;
    for (const Span& s : l.spans) {
        for (char32_t c : decodeUtf8(s.text)) {
            chars.push_back(c);
            styles.push_back(s.style);
        }
    }
    const auto w = static_cast<std::size_t>(std::max(1, width));
    if (chars.size() <= w) {
        return {l};
    }
    std::vector<Line> out;
    std::size_t start = 0;
    while (start < chars.size()) {
        std::size_t end = chars.size();
        if (end - start > w) {
            // Between two items ("@ z12  threat no live") first, else between two words.
            const std::size_t gap = chars.rfind(U"  ", start + w);
            const std::size_t space = chars.rfind(U' ', start + w);
            end = gap != std::u32string::npos && gap > start       ? gap
                  : space != std::u32string::npos && space > start ? space
                                                                   : start + w;
        }
        Line piece{{}, l.priority};
        std::size_t last = end;
        while (last > start && chars[last - 1] == U' ') {
            --last;
        }
        for (std::size_t i = start; i < last; ++i) {
            if (piece.spans.empty() || !(piece.spans.back().style == styles[i])) {
                piece.spans.push_back({"", styles[i]});
            }
            piece.spans.back().text += encodeUtf8(chars[i]);
        }
        out.push_back(std::move(piece));
        start = end;
        while (start < chars.size() && chars[start] == U' ') {
            ++start;
        }
    }
    return out;
}

void drawLine(FrameBuffer& buf, int x, int y, int width, const Line& l) {
    int cx = x;
    for (const Span& s : l.spans) {
        const int room = x + width - cx;
        if (room <= 0) {
            break;
        }
        cx += buf.text(cx, y, s.text, s.style, room);
    }
}

/** Bars of the learning curve in r, the last values that fit, scaled to the largest. */
void drawBars(FrameBuffer& buf, Rect r, const std::vector<double>& values, bool unicode) {
    if (r.empty() || values.empty()) {
        return;
    }
    const int n = std::min(static_cast<int>(values.size()), r.w);
    const std::size_t first = values.size() - static_cast<std::size_t>(n);
    double top = 1.0;
    for (std::size_t i = first; i < values.size(); ++i) {
        top = std::max(top, values[i]);
    }
    static constexpr char32_t kUni[] = {
        U'\u2581', U'\u2582', U'\u2583', U'\u2584', U'\u2585', U'\u2586', U'\u2587', U'\u2588'};
    static constexpr char32_t kAscii[] = {U'_', U'.', U'-', U'=', U'+', U'*', U'%', U'#'};
    const char32_t* ramp = unicode ? kUni : kAscii;
    for (int i = 0; i < n; ++i) {
        const double v = std::max(0.0, values[first + static_cast<std::size_t>(i)]);
        // Eighths of the chart's height; at least one so a zero still shows the baseline.
        const int eighths = std::max(1, static_cast<int>(std::lround(v / top * 8.0 * r.h)));
        for (int row = 0; row < r.h; ++row) {
            const int below = row * 8; // eighths under this row
            const int here = std::clamp(eighths - below, 0, 8);
            const int y = r.bottom() - 1 - row;
            if (here == 0) {
                continue;
            }
            buf.put(r.x + i, y, ramp[here - 1], kBoldText);
        }
    }
}

} // namespace

// paneCommand() is made from the key table (src/ui/key_table.cpp).

std::vector<HelpLine> paneKeyHelp() {
    return keyHelp(KeyContext::Pane);
}

int DebugPane::level(double v, double lo, double hi, int n) {
    if (n <= 1 || !(hi > lo) || !std::isfinite(v)) {
        return n > 1 && std::isfinite(v) && hi == lo ? n / 2 : 0;
    }
    const double t = (v - lo) / (hi - lo);
    return std::clamp(static_cast<int>(t * n), 0, n - 1);
}

int DebugPane::heat(const ValueMap& map, const MapEntry& e, bool visits, int n) {
    if (visits || !map.hasValues) {
        return level(std::log1p(e.visits), 0.0, std::log1p(map.maxVisits), n);
    }
    return level(e.value, map.minValue, map.maxValue, n);
}

std::u32string DebugPane::shades() const {
    return unicode_ ? U" \u2591\u2592\u2593\u2588" : U" .:-=+*%#";
}

std::string DebugPane::compact(double v, int width) {
    if (width <= 0) {
        return "";
    }
    if (!std::isfinite(v)) {
        return std::string(static_cast<std::size_t>(std::min(width, 3)), '?');
    }
    if (v == 0.0) {
        return "0";
    }
    const double a = std::abs(v);
    std::vector<std::string> tries;
    if (a < 1000) {
        tries = {format("%.2f", v), format("%.1f", v), format("%.0f", v)};
    }
    tries.push_back(format("%.1fk", v / 1e3));
    tries.push_back(format("%.0fk", v / 1e3));
    tries.push_back(format("%.0fM", v / 1e6));
    for (std::string& s : tries) {
        // "0.50" -> ".50" and "-0.5" -> "-.5" when that makes it fit.
        if (columns(s) > width && s.rfind("0.", 0) == 0) {
            s.erase(0, 1);
        } else if (columns(s) > width && s.rfind("-0.", 0) == 0) {
            s.erase(1, 1);
        }
        if (columns(s) <= width) {
            return s;
        }
    }
    return std::string(static_cast<std::size_t>(width), '#');
}

namespace {

struct Blocks {
    int bw = 0;
    int bh = 0;
};

/** The largest blocks for nx x ny entries in rw x rh that keep roughly the entries' shape. */
Blocks fitBlocks(int rw, int rh, int nx, int ny, double aspect) {
    if (nx <= 0 || ny <= 0 || rw < nx || rh < ny) {
        return {};
    }
    for (int bh = std::min(kMaxBlockH, rh / ny); bh >= 1; --bh) {
        const double ideal = bh * aspect;
        const int bw = std::min({static_cast<int>(std::lround(ideal)), rw / nx, kMaxBlockW});
        if (bw >= 1 && (bh == 1 || bw >= 0.7 * ideal)) {
            return {bw, bh};
        }
    }
    return {};
}

} // namespace

DebugPane::Geometry DebugPane::geometry(Rect r, const DebugSnapshot& snap) const {
    Geometry g;
    const Rect body{r.x, r.y + 1, r.w, r.h - 1};
    const ValueMap& map = snap.map;
    const int nx = std::max(1, map.width);
    const int ny = std::max(1, map.height);

    // Beside: the map on the left, a column of status lines on the right.
    const int infoW = std::clamp(body.w / 3, kInfoColumnMin, kInfoColumnMax);
    const Blocks side = fitBlocks(body.w - infoW - 1, body.h - 1, nx, ny, map.aspect);
    // Below: the map on top, status lines under the legend.
    Blocks below = fitBlocks(body.w, body.h - 1 - kMinInfoRows, nx, ny, map.aspect);
    if (below.bw == 0) {
        below = fitBlocks(body.w, body.h - 1 - kTightInfoRows, nx, ny, map.aspect);
    }
    const int sideArea = side.bw * side.bh;
    const int belowArea = below.bw * below.bh;
    g.beside = sideArea > 0 && sideArea * 4 >= belowArea * 3;
    Blocks b = g.beside ? side : below;
    int visX = nx;
    int visY = ny;
    if (b.bw == 0) {
        // Even one column per entry is too much: show the part of the map around the cursor.
        b = {1, 1};
        visX = std::max(0, std::min(nx, body.w));
        visY = std::max(0, std::min(ny, body.h - 1 - kTightInfoRows));
    }
    g.blockW = b.bw;
    g.blockH = b.bh;
    const int mw = visX * b.bw;
    const int mh = visY * b.bh;
    const int mx = g.beside ? body.x : body.x + std::max(0, (body.w - mw) / 2);
    g.map = {mx, body.y, mw, mh};
    g.firstX = std::clamp(map.cursor.x - visX / 2, 0, std::max(0, nx - visX));
    g.firstY = std::clamp(map.cursor.y - visY / 2, 0, std::max(0, ny - visY));
    if (g.beside) {
        g.legend = {body.x, body.y + mh, std::max(mw, std::min(body.w, kInfoColumnMin)), 1};
        const int ix = std::max(g.map.right(), g.legend.right()) + 2;
        g.info = {ix, body.y, std::max(0, body.right() - ix), body.h};
    } else {
        g.legend = {body.x, body.y + mh, body.w, 1};
        g.info = {
            body.x, g.legend.bottom(), body.w, std::max(0, body.bottom() - g.legend.bottom())};
    }
    return g;
}

void DebugPane::drawMap(FrameBuffer& buf,
                        const DebugSnapshot& snap,
                        Rect where,
                        int bw,
                        int bh,
                        int firstX,
                        int firstY,
                        bool visits,
                        bool numbers) const {
    const ValueMap& map = snap.map;
    visits = visits || !map.hasValues;
    const std::u32string shade = shades();
    const int nShade = static_cast<int>(shade.size());
    // The heat: the fill glyph, and with colour a solid background (the glyph in the same
    // colour, so a text capture still shows the shading).
    auto fillFor = [&](const MapEntry& e, Style& fs, char32_t& glyph) {
        const int lv = heat(map, e, visits, nShade);
        glyph = shade[static_cast<std::size_t>(lv)];
        if (color_) {
            const int c = std::clamp(lv * kRampSteps / nShade, 0, kRampSteps - 1);
            fs = {kRamp[c], kRamp[c], kPlain};
        } else {
            fs = kText;
        }
    };
    // A glyph drawn over the heat: readable on its background colour.
    auto onStyle = [&](const MapEntry& e, std::uint8_t attrs) {
        if (!color_) {
            return Style{Color::Default, Color::Default, attrs};
        }
        const int lv = heat(map, e, visits, kRampSteps);
        return Style{kOnRamp[lv], kRamp[lv], attrs};
    };
    const bool cursorShown = !snap.cursorFollows;
    const char32_t obstacleGlyph = unicode_ ? U'\u2573' : U'X';
    const int visX = bw > 0 ? where.w / bw : 0;
    const int visY = bh > 0 ? where.h / bh : 0;
    for (int vy = 0; vy < visY; ++vy) {
        for (int vx = 0; vx < visX; ++vx) {
            const int mx = firstX + vx;
            const int my = firstY + vy;
            if (mx >= map.width || my >= map.height) {
                continue;
            }
            const MapEntry& e = map.at(mx, my);
            const core::Vec2 here{mx, my};
            const int bx = where.x + vx * bw;
            const int by = where.y + vy * bh;
            const bool isNpc = here == map.npc;
            const bool isPlayer = here == map.player;
            const bool isCursor = cursorShown && here == map.cursor;
            if (e.state < 0) {
                buf.fill({bx, by, bw, bh}, e.obstacle ? obstacleGlyph : U' ', kDimText);
                if (isPlayer) {
                    buf.put(bx + (bw - 1) / 2, by + (bh - 1) / 2, U'@', kBoldText);
                }
                continue;
            }
            Style hs;
            char32_t hg = U' ';
            fillFor(e, hs, hg);
            const std::uint8_t arrowAttrs =
                e.changed ? std::uint8_t{kReverse | kBold} : std::uint8_t{e.sure ? kBold : kDim};
            const bool hasArrow = e.arrow != Dir::None;
            const char32_t ag = arrowGlyph(e.arrow);
            buf.fill({bx, by, bw, bh}, hg, hs);
            if (bw < 3) {
                // One or two columns: one glyph, the heat in its colour or (mono) its attribute.
                Style gs = onStyle(e, arrowAttrs);
                if (!color_ && !e.changed) {
                    static constexpr std::uint8_t kMono[] = {kDim, kPlain, kBold};
                    gs.attrs = kMono[heat(map, e, visits, 3)];
                }
                char32_t gl = hasArrow ? ag : hg;
                if (!hasArrow) {
                    gs = hs;
                }
                if (isCursor) {
                    gl = U'+';
                    gs.attrs = kReverse | kBold;
                }
                if (isPlayer || isNpc) {
                    gl = isNpc ? U'N' : U'@';
                    gs.attrs = kBold;
                }
                buf.put(bx, by + (bh - 1) / 2, gl, gs);
                continue;
            }
            const int arrowRow = by + (bh - 1) / 2;
            const int arrowCol = bx + (bw - 1) / 2;
            const int numberRow = bh >= 2 ? arrowRow + 1 : -1;
            const int markerRow = bh >= 3 ? by : arrowRow;
            if (hasArrow) {
                const Style as = onStyle(e, arrowAttrs);
                if (bw >= 5) {
                    // A blank either side keeps the arrow readable on dense shading.
                    const Style pad = e.changed ? as : onStyle(e, kPlain);
                    buf.put(arrowCol - 1, arrowRow, U' ', pad);
                    buf.put(arrowCol + 1, arrowRow, U' ', pad);
                }
                buf.put(arrowCol, arrowRow, ag, as);
            }
            if (numbers && numberRow >= 0 && bw >= 4) {
                const std::string num =
                    visits ? count(e.visits, bw - 1) : compact(e.value, bw - (bw >= 6 ? 2 : 1));
                buf.text(bx + (bw - columns(num) + 1) / 2, numberRow, num, onStyle(e, kPlain));
            }
            if (isCursor) {
                buf.put(bx, arrowRow, U'[', onStyle(e, kBold | kReverse));
                buf.put(bx + bw - 1, arrowRow, U']', onStyle(e, kBold | kReverse));
            }
            if (isNpc) {
                buf.put(bx, markerRow, U'N', onStyle(e, kBold));
            }
            if (isPlayer) {
                buf.put(bx + bw - 1, markerRow, U'@', onStyle(e, kBold));
            }
        }
    }
}

void DebugPane::drawLegend(
    FrameBuffer& buf, Rect where, const ValueMap& map, bool visits, bool monoOneColumn) const {
    if (where.empty()) {
        return;
    }
    visits = visits || !map.hasValues;
    const std::u32string shade = shades();
    const int nShade = static_cast<int>(shade.size());
    const int y = where.y;
    int x = where.x;
    const double lo = visits ? 0.0 : map.minValue;
    const double hi = visits ? map.maxVisits : map.maxValue;
    const int steps = monoOneColumn ? 3 : (color_ ? kRampSteps : nShade);
    const int rampW = monoOneColumn ? 3 : std::min(steps, std::max(3, where.w - 16));
    const int numW = std::max(3, std::min(7, (where.w - rampW - 4) / 2));
    x += buf.text(x, y, visits ? "n " : "V ", kDimText);
    x += buf.text(x, y, visits ? count(lo, numW) : compact(lo, numW), kText) + 1;
    const bool brackets = !monoOneColumn && !color_;
    if (brackets) {
        buf.put(x++, y, U'[', kDimText);
    }
    for (int i = 0; i < rampW; ++i) {
        const int lv = rampW > 1 ? i * (steps - 1) / (rampW - 1) : 0;
        if (monoOneColumn) {
            static constexpr std::uint8_t kMono[] = {kDim, kPlain, kBold};
            buf.put(x + i, y, U'>', {Color::Default, Color::Default, kMono[lv]});
        } else if (color_) {
            buf.put(x + i,
                    y,
                    shade[static_cast<std::size_t>(lv * nShade / steps)],
                    {kRamp[lv], kRamp[lv], kPlain});
        } else {
            buf.put(x + i, y, shade[static_cast<std::size_t>(lv)], kText);
        }
    }
    x += rampW;
    if (brackets) {
        buf.put(x++, y, U']', kDimText);
    }
    x += 1;
    x += buf.text(x, y, visits ? count(hi, numW) : compact(hi, numW), kText);
    if (visits) {
        buf.text(x, y, " (log)", kDimText, where.right() - x);
    }
}

void DebugPane::draw(FrameBuffer& buf,
                     Rect r,
                     const DebugSnapshot& snap,
                     const PaneExtras& extras) const {
    const Rect old = buf.clip();
    const Rect area = intersect(r, old);
    if (area.empty()) {
        return;
    }
    buf.setClip(area);
    buf.fill(r, U' ', kText);
    const ValueMap& map = snap.map;
    const bool zone = map.level == ViewLevel::Zone;
    const bool visits = snap.showVisits || !map.hasValues;
    const agent::SolverStatus& st = snap.solver;

    // Title bar.
    {
        const Style ts = st.stepping ? kStepTitle : kTitle;
        buf.fill({r.x, r.y, r.w, 1}, U' ', ts);
        std::string left =
            std::string(visits ? "visits" : "value") + " " +
            (zone ? "zone " + std::to_string(map.width) + "x" + std::to_string(map.height)
                  : std::string("ego cells"));
        const bool slice = snap.playerPinned || snap.ball != BallSlice::Live || !snap.cursorFollows;
        const std::string right = st.stepping ? "STEP" : (slice ? "slice" : "live");
        buf.text(r.x + 1, r.y, left, ts, r.w - 1);
        const int rx = r.right() - 1 - columns(right);
        if (rx > r.x + 1 + columns(left)) {
            buf.text(rx, r.y, right, ts);
        }
    }

    const Geometry g = geometry(r, snap);
    drawMap(buf, snap, g.map, g.blockW, g.blockH, g.firstX, g.firstY, visits, snap.numbers);
    drawLegend(buf, g.legend, map, visits, !color_ && g.blockW < 3);

    // A big pane beside the map has room under it: the same slice's visits as a second map.
    if (g.beside && !visits) {
        const int top = g.legend.bottom() + 1;
        const int rows = r.bottom() - top - 2;
        const int nx = std::max(1, map.width);
        const int ny = std::max(1, map.height);
        const Blocks vb = fitBlocks(g.map.w, rows, nx, ny, map.aspect);
        if (vb.bw >= 3 && rows >= 2 * ny) {
            buf.text(g.map.x, top, "visits of this slice", kBoldText, g.map.w);
            const Rect vm{g.map.x, top + 1, vb.bw * nx, vb.bh * ny};
            drawMap(buf, snap, vm, vb.bw, vb.bh, 0, 0, true, snap.numbers);
            drawLegend(buf, {g.map.x, vm.bottom(), g.legend.w, 1}, map, true, false);
        }
    }

    // Status lines.
    std::vector<Line> lines;
    const char* arrowsText = "^>v<";
    const Rect info = g.info;
    const int ncols = g.beside ? 1 : std::max(1, info.w / (kInfoColumnMin + 6));
    const int colW = std::max(1, info.w / ncols);
    if (st.stepping) {
        lines.push_back(line(0,
                             {{"sweep " + std::to_string(st.sweeps), kBoldText},
                              {"  res " + sig2(st.residual), kText}}));
        // The last few residuals, as many as fit, the newest last.
        std::vector<std::string> parts;
        int used = 3;
        for (auto it = st.recentResiduals.rbegin(); it != st.recentResiduals.rend(); ++it) {
            std::string p = " "; // (not " " + string: GCC's -O3 -Wrestrict false positive)
            p += sig2(*it);
            if (used + columns(p) > colW - 1) {
                break;
            }
            used += columns(p);
            parts.push_back(p);
        }
        std::string hist = "res";
        for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
            hist += *it;
        }
        lines.push_back(line(1, {{parts.empty() ? "res: . sweeps once" : hist, kText}}));
    } else if (st.available) {
        // What the number is: the max change (the paper's rule) or the span (a background solve).
        const bool span = st.stopRule == learning::StopRule::Span;
        lines.push_back(line(0,
                             {{"sweep " + std::to_string(st.sweeps), kBoldText},
                              {(span ? "  span " : "  res ") + sig2(st.residual), kText}}));
    } else {
        lines.push_back(
            line(0,
                 {{"no policy", kWarn},
                  {extras.training.empty() ? ": press c" : ": " + extras.training, kText}}));
    }
    {
        std::string who =
            zone ? "@ z" + std::to_string(map.player.y * snap.zones + map.player.x)
                 : "@ " + std::to_string(map.player.x) + "," + std::to_string(map.player.y);
        who += snap.playerPinned ? " pin" : "";
        std::string ball;
        if (zone) {
            ball = snap.ball == BallSlice::Live
                       ? std::string("threat ") + (snap.liveBall ? "yes" : "no") + " live"
                   : snap.ball == BallSlice::On ? "threat ON"
                                                : "threat off";
        } else {
            ball = snap.ball == BallSlice::Live
                       ? std::string("ball ") + (snap.liveBall ? "near" : "none") + " live"
                   : snap.ball == BallSlice::On ? "ball from E, 2 ticks"
                                                : "ball none";
        }
        lines.push_back(line(1, {{who + "  ", kText}, {ball, kText}}));
        if (!zone && snap.ball == BallSlice::Live && !snap.liveBall && !st.stepping) {
            // Without a ball the zone level steers: the ego map has no arrows to show.
            lines.push_back(line(1, {{"no ball now: t tries one", kWarn}}));
        }
    }
    if (st.available) {
        lines.push_back(line(
            2,
            {{st.converged ? "converged" : "not conv.", st.converged ? kGood : kWarn},
             {(st.stopRule == learning::StopRule::Span ? "  loss<" : "  |V-V*|<") + sig2(st.bound),
              kText}}));
    }
    {
        // This level's observations (the status line's `obs` counts every level's).
        std::string obs = (zone ? "zone obs " : "ego obs ") + std::to_string(st.observations);
        if (st.stepping) {
            obs = "snapshot of " + std::to_string(st.observationsAtSolve) + " obs";
        } else if (st.available) {
            obs += "  solve " + format("%.1f", st.solveMs) + " ms";
        }
        lines.push_back(line(3, {{obs, kText}}));
    }
    if (!st.stepping && st.available) {
        lines.push_back(line(5,
                             {{"solved t" + std::to_string(st.tickAtSolve) + ", " +
                                   std::to_string(st.observationsAtSolve) + " obs",
                               kDimText}}));
    }
    if (extras.online) {
        lines.push_back(
            line(4,
                 {{"D " + sig2(extras.divergence) + "/" + sig2(extras.threshold), kText},
                  {extras.solving ? " solving" : "", kWarn},
                  {" solves " + std::to_string(extras.solves), kText}}));
        if (extras.policyTick >= 0) {
            lines.push_back(line(6,
                                 {{"policy t" + std::to_string(extras.policyTick) + " (" +
                                       format("%.1f", extras.lastSolveMs) + " ms)",
                                   kDimText}}));
        }
    }
    if (snap.numbers) {
        const agent::CursorInfo& c = snap.cursor;
        const std::string where =
            zone ? "z" + std::to_string(map.cursor.y * snap.zones + map.cursor.x)
                 : std::to_string(map.cursor.x) + "," + std::to_string(map.cursor.y);
        if (c.state < 0) {
            lines.push_back(line(2, {{"cursor " + where + ": no state", kText}}));
        } else {
            lines.push_back(line(
                2,
                {{"cursor " + where, kBoldText},
                 {c.hasQ ? " V " + compact(c.value, 7) : "", kText},
                 {c.arrow == Dir::None ? ""
                                       : std::string(" ") + static_cast<char>(arrowGlyph(c.arrow)) +
                                             (c.sure ? "" : " (FSM)"),
                  kBoldText}}));
            if (c.hasQ) {
                Line q{{{"Q", kDimText}}, 2};
                for (int a = 0; a < 4; ++a) {
                    const bool best = core::dirFromIndex(a) == c.arrow;
                    q.spans.push_back({std::string(a == 0 ? "" : " ") + arrowsText[a] +
                                           compact(c.q[static_cast<std::size_t>(a)], 5),
                                       best ? kBoldText : kText});
                }
                lines.push_back(q);
            }
            Line n{{{"n", kDimText}}, 3};
            for (int a = 0; a < 4; ++a) {
                n.spans.push_back({std::string(" ") + arrowsText[a] +
                                       count(c.visits[static_cast<std::size_t>(a)], 4),
                                   kText});
            }
            lines.push_back(n);
            lines.push_back(line(5, {{c.description, kDimText}}));
        }
    }
    if (!snap.moveRule.empty()) {
        lines.push_back(line(7, {{"moved by: " + snap.moveRule, kText}}));
    }
    for (std::size_t k = 0; k < snap.learnedReward.size(); ++k) {
        lines.push_back(line(7, {{snap.learnedReward[k], k == 0 ? kBoldText : kText}}));
    }
    lines.push_back(line(6, {{"N npc  @ player  dim FSM", kDimText}}));
    if (extras.online) {
        // What the D line measures: the model's change since the policy was solved (a re-solve
        // starts when it reaches the threshold, --kl-threshold).
        lines.push_back(line(6, {{"D: model change/re-solve", kDimText}}));
    }
    if (st.stepping) {
        lines.push_back(line(6, {{". sweep  G conv  0 V=0", kDimText}}));
        lines.push_back(line(6, {{"S leave  rev: changed", kDimText}}));
    } else {
        lines.push_back(line(7, {{"S step  n nums  z level", kDimText}}));
    }

    // Flow: the most important lines that fit (one row is kept for the learning curve), in
    // order, top to bottom, column after column. A line wider than its column wraps at a space.
    if (info.empty()) {
        buf.setClip(old);
        return;
    }
    {
        std::vector<Line> wrapped;
        for (const Line& l : lines) {
            for (Line& piece : wrapLine(l, colW - 1)) {
                wrapped.push_back(std::move(piece));
            }
        }
        lines = std::move(wrapped);
    }
    const int capacity = info.h * ncols - 1;
    std::vector<std::size_t> order(lines.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        order[i] = i;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return lines[a].priority < lines[b].priority;
    });
    std::vector<bool> keep(lines.size(), false);
    for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < capacity; ++k) {
        keep[order[k]] = true;
    }
    int col = 0;
    int row = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (!keep[i]) {
            continue;
        }
        if (row >= info.h) {
            ++col;
            row = 0;
        }
        drawLine(buf, info.x + col * colW, info.y + row, colW - 1, lines[i]);
        ++row;
    }
    if (row >= info.h) {
        ++col;
        row = 0;
    }
    if (col < ncols) {
        // The learning curve: hits per 100 balls, the block in progress last.
        std::vector<double> curve;
        for (std::size_t i = 0; i < extras.curve.size(); ++i) {
            const bool last = i + 1 == extras.curve.size();
            if (!last) {
                curve.push_back(extras.curve[i]);
            } else if (extras.curveFill > 0) {
                curve.push_back(extras.curve[i] * 100.0 / extras.curveFill);
            }
        }
        const int x = info.x + col * colW;
        const int w = colW - 1;
        const int rowsLeft = std::min(info.h - row, kChartMaxRows);
        const std::string now = curve.empty() ? "no balls yet" : format("%.0f", curve.back());
        if (rowsLeft >= 3) {
            std::string label = "hits/100 balls: " + now;
            const std::string in = " (" + std::to_string(extras.curveFill) + " in)";
            if (extras.curveFill > 0 && columns(label + in) <= w) {
                label += in; // only whole: never "(34 i"
            }
            buf.text(x, info.y + row, label, kText, w);
            drawBars(buf, {x, info.y + row + 1, w, rowsLeft - 1}, curve, unicode_);
        } else {
            const int lw = buf.text(x, info.y + row, "hits/100 ", kDimText, w);
            const int nw = columns(now) + 1;
            drawBars(buf, {x + lw, info.y + row, std::max(0, w - lw - nw), 1}, curve, unicode_);
            const int bars = std::min(static_cast<int>(curve.size()), std::max(0, w - lw - nw));
            buf.text(x + lw + bars + (bars > 0 ? 1 : 0),
                     info.y + row,
                     now,
                     kText,
                     std::max(0, w - lw - bars));
        }
    }
    buf.setClip(old);
}

} // namespace dodge::ui
