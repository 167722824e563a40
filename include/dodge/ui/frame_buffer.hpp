/** A plain grid of styled character cells: the renderer draws here, the terminal presents it. */
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dodge::ui {

/**
 * The eight basic terminal colours plus the terminal's default. Only these, because they exist
 * on every colour terminal (COLORS >= 8); the terminal maps them to colour pairs lazily.
 */
enum class Color : std::uint8_t { Default, Black, Red, Green, Yellow, Blue, Magenta, Cyan, White };

/** Attribute bits of a Style (combine with |). */
enum Attr : std::uint8_t { kPlain = 0, kBold = 1, kReverse = 2, kDim = 4 };

/**
 * How a cell looks. Colours are hints: in monochrome only the attributes are shown, so nothing
 * may be told apart by colour alone.
 */
struct Style {
    Color fg = Color::Default;
    Color bg = Color::Default;
    std::uint8_t attrs = kPlain;
    friend constexpr bool operator==(Style, Style) = default;
};

/**
 * One terminal column. The glyph is a single Unicode code point that occupies exactly one
 * column (ASCII, box drawing, block shades, middle dot); wide characters are not supported.
 */
struct Cell {
    char32_t glyph = U' ';
    Style style;
    friend constexpr bool operator==(Cell, Cell) = default;
};

/** A rectangle of cells; x grows right, y grows down. Empty when w or h is <= 0. */
struct Rect {
    int x = 0;
    int y = 0;
    int w = 0;
    int h = 0;
    constexpr bool empty() const { return w <= 0 || h <= 0; }
    constexpr int right() const { return x + w; }  ///< one past the last column
    constexpr int bottom() const { return y + h; } ///< one past the last row
    constexpr bool contains(int px, int py) const {
        return px >= x && py >= y && px < right() && py < bottom();
    }
    friend constexpr bool operator==(Rect, Rect) = default;
};

/** The overlap of two rectangles (empty when they do not overlap). */
Rect intersect(Rect a, Rect b);

/** Decode UTF-8 into code points; invalid bytes become U+FFFD. */
std::u32string decodeUtf8(std::string_view text);
/** Encode one code point as UTF-8. */
std::string encodeUtf8(char32_t c);
/**
 * Break `text` into lines of at most `width` columns at spaces, never inside a word; a single
 * word wider than `width` is the only thing ever split. `maxLines` > 0 caps the count: the last
 * line then ends in " ..." where words were left out. Empty text gives no lines.
 */
std::vector<std::string> wrapWords(std::string_view text, int width, int maxLines = 0);

/** The glyphs of a box border. */
struct BoxGlyphs {
    char32_t horizontal = U'-';
    char32_t vertical = U'|';
    char32_t topLeft = U'+';
    char32_t topRight = U'+';
    char32_t bottomLeft = U'+';
    char32_t bottomRight = U'+';
    static constexpr BoxGlyphs ascii() { return {}; }
    static constexpr BoxGlyphs unicode() {
        return {U'\u2500', U'\u2502', U'\u250c', U'\u2510', U'\u2514', U'\u2518'};
    }
};

/**
 * A width x height grid of cells. Every drawing call clips: nothing is ever written outside the
 * grid (negative or too-large coordinates are simply dropped), so callers may draw into any size,
 * including 0 x 0 and 1 x 1.
 */
class FrameBuffer {
public:
    FrameBuffer() = default;
    FrameBuffer(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    Rect bounds() const { return {0, 0, width_, height_}; }

    /** Resize (negative sizes count as 0) and clear every cell to a blank default. */
    void reset(int width, int height);
    /** Blank every cell with `style`. */
    void clear(Style style = {});

    /**
     * Restrict all later drawing to r (intersected with the grid) until resetClip(): a panel
     * drawn into its own rectangle can never spill onto its neighbours.
     */
    void setClip(Rect r);
    void resetClip() { clip_ = bounds(); }
    Rect clip() const { return clip_; }

    bool inBounds(int x, int y) const { return bounds().contains(x, y); }
    /** Whether a put at (x, y) would land: inside the grid and the clip rectangle. */
    bool writable(int x, int y) const { return clip_.contains(x, y); }
    /** The cell at (x, y); a blank default cell when outside. */
    const Cell& at(int x, int y) const;

    /** Set one cell; ignored outside the grid. */
    void put(int x, int y, char32_t glyph, Style style = {});
    /**
     * Write UTF-8 text on row y from column x, one column per code point, stopping after
     * `maxColumns` columns (negative = no limit). Returns the number of columns the text spans
     * (clipped or not), so callers can lay out what follows.
     */
    int text(int x, int y, std::string_view utf8, Style style = {}, int maxColumns = -1);
    /** Fill a rectangle (clipped) with one glyph. */
    void fill(Rect r, char32_t glyph, Style style = {});
    /** Draw the border of r (clipped); rectangles narrower or lower than 2 get a partial border. */
    void box(Rect r, const BoxGlyphs& glyphs, Style style = {});

    /** One row as UTF-8 (every column, trailing blanks included); empty when outside. */
    std::string rowText(int y) const;
    /** All rows as UTF-8, for tests and debugging (glyphs only, no styles). */
    std::vector<std::string> toText() const;

    /** Same size and same cells (the clip rectangle is not compared). */
    friend bool operator==(const FrameBuffer& a, const FrameBuffer& b) {
        return a.width_ == b.width_ && a.height_ == b.height_ && a.cells_ == b.cells_;
    }

private:
    int width_ = 0;
    int height_ = 0;
    Rect clip_;
    std::vector<Cell> cells_;
};

} // namespace dodge::ui
