// FrameBuffer: a clipped grid of styled cells, plus small UTF-8 helpers.
#include "dodge/ui/frame_buffer.hpp"

#include <algorithm>

namespace dodge::ui {

namespace {
const Cell kBlank{};
constexpr char32_t kReplacement = U'\uFFFD';
} // namespace

Rect intersect(Rect a, Rect b) {
    const int x0 = std::max(a.x, b.x);
    const int y0 = std::max(a.y, b.y);
    const int x1 = std::min(a.right(), b.right());
    const int y1 = std::min(a.bottom(), b.bottom());
    if (x1 <= x0 || y1 <= y0) {
        return {};
    }
    return {x0, y0, x1 - x0, y1 - y0};
}

std::u32string decodeUtf8(std::string_view text) {
    std::u32string out;
    out.reserve(text.size());
    std::size_t i = 0;
    while (i < text.size()) {
        const auto b0 = static_cast<unsigned char>(text[i]);
        int extra = 0;
        char32_t c = 0;
        if (b0 < 0x80) {
            c = b0;
        } else if ((b0 & 0xE0) == 0xC0) {
            extra = 1;
            c = b0 & 0x1Fu;
        } else if ((b0 & 0xF0) == 0xE0) {
            extra = 2;
            c = b0 & 0x0Fu;
        } else if ((b0 & 0xF8) == 0xF0) {
            extra = 3;
            c = b0 & 0x07u;
        } else {
            out.push_back(kReplacement);
            ++i;
            continue;
        }
        if (i + static_cast<std::size_t>(extra) >= text.size()) {
            out.push_back(kReplacement); // truncated sequence at the end
            break;
        }
        bool ok = true;
        for (int k = 1; k <= extra; ++k) {
            const auto b = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
            if ((b & 0xC0) != 0x80) {
                ok = false;
                break;
            }
            c = (c << 6u) | (b & 0x3Fu);
        }
        if (!ok) {
            out.push_back(kReplacement);
            ++i;
            continue;
        }
        out.push_back(c);
        i += static_cast<std::size_t>(extra) + 1;
    }
    return out;
}

std::string encodeUtf8(char32_t c) {
    std::string out;
    if (c < 0x80) {
        out.push_back(static_cast<char>(c));
    } else if (c < 0x800) {
        out.push_back(static_cast<char>(0xC0 | (c >> 6u)));
        out.push_back(static_cast<char>(0x80 | (c & 0x3Fu)));
    } else if (c < 0x10000) {
        out.push_back(static_cast<char>(0xE0 | (c >> 12u)));
        out.push_back(static_cast<char>(0x80 | ((c >> 6u) & 0x3Fu)));
        out.push_back(static_cast<char>(0x80 | (c & 0x3Fu)));
    } else if (c < 0x110000) {
        out.push_back(static_cast<char>(0xF0 | (c >> 18u)));
        out.push_back(static_cast<char>(0x80 | ((c >> 12u) & 0x3Fu)));
        out.push_back(static_cast<char>(0x80 | ((c >> 6u) & 0x3Fu)));
        out.push_back(static_cast<char>(0x80 | (c & 0x3Fu)));
    } else {
        out = encodeUtf8(kReplacement);
    }
    return out;
}

namespace {

std::string encodeAll(const std::u32string& s) {
    std::string out;
    for (char32_t c : s) {
        out += encodeUtf8(c);
    }
    return out;
}

} // namespace

std::vector<std::string> wrapWords(std::string_view text, int width, int maxLines) {
    std::vector<std::u32string> lines;
    if (width <= 0) {
        return {};
    }
    const auto w = static_cast<std::size_t>(width);
    std::vector<std::u32string> words;
    std::u32string word;
    for (char32_t c : decodeUtf8(text)) {
        if (c == U' ' || c == U'\n') {
            if (!word.empty()) {
                words.push_back(word);
                word.clear();
            }
        } else {
            word.push_back(c);
        }
    }
    if (!word.empty()) {
        words.push_back(word);
    }
    std::u32string line;
    for (std::u32string& wd : words) {
        while (wd.size() > w) { // only a word wider than a whole line is ever split
            if (!line.empty()) {
                lines.push_back(line);
                line.clear();
            }
            lines.push_back(wd.substr(0, w));
            wd.erase(0, w);
        }
        if (wd.empty()) {
            continue;
        }
        if (line.empty()) {
            line = wd;
        } else if (line.size() + 1 + wd.size() <= w) {
            line += U' ';
            line += wd;
        } else {
            lines.push_back(line);
            line = wd;
        }
    }
    if (!line.empty()) {
        lines.push_back(line);
    }
    if (maxLines > 0 && lines.size() > static_cast<std::size_t>(maxLines)) {
        lines.resize(static_cast<std::size_t>(maxLines));
        std::u32string& last = lines.back();
        while (last.size() + 4 > w && last.find(U' ') != std::u32string::npos) {
            last.erase(last.rfind(U' ')); // drop whole words until the " ..." fits
        }
        if (last.size() + 4 > w) {
            last.resize(w >= 4 ? w - 4 : 0);
        }
        last += U" ...";
        if (last.size() > w) {
            last.resize(w);
        }
    }
    std::vector<std::string> out;
    out.reserve(lines.size());
    for (const std::u32string& l : lines) {
        out.push_back(encodeAll(l));
    }
    return out;
}

FrameBuffer::FrameBuffer(int width, int height) {
    reset(width, height);
}

void FrameBuffer::reset(int width, int height) {
    width_ = std::max(0, width);
    height_ = std::max(0, height);
    cells_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), Cell{});
    clip_ = bounds();
}

void FrameBuffer::clear(Style style) {
    std::fill(cells_.begin(), cells_.end(), Cell{U' ', style});
}

void FrameBuffer::setClip(Rect r) {
    clip_ = intersect(r, bounds());
}

const Cell& FrameBuffer::at(int x, int y) const {
    if (!inBounds(x, y)) {
        return kBlank;
    }
    return cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                  static_cast<std::size_t>(x)];
}

void FrameBuffer::put(int x, int y, char32_t glyph, Style style) {
    if (!writable(x, y)) {
        return;
    }
    cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x)] = Cell{glyph, style};
}

int FrameBuffer::text(int x, int y, std::string_view utf8, Style style, int maxColumns) {
    const std::u32string chars = decodeUtf8(utf8);
    int n = static_cast<int>(chars.size());
    if (maxColumns >= 0) {
        n = std::min(n, maxColumns);
    }
    for (int i = 0; i < n; ++i) {
        put(x + i, y, chars[static_cast<std::size_t>(i)], style);
    }
    return n;
}

void FrameBuffer::fill(Rect r, char32_t glyph, Style style) {
    const Rect c = intersect(r, clip_);
    for (int y = c.y; y < c.bottom(); ++y) {
        for (int x = c.x; x < c.right(); ++x) {
            put(x, y, glyph, style);
        }
    }
}

void FrameBuffer::box(Rect r, const BoxGlyphs& g, Style style) {
    if (r.empty()) {
        return;
    }
    const int x1 = r.right() - 1;
    const int y1 = r.bottom() - 1;
    for (int x = r.x + 1; x < x1; ++x) {
        put(x, r.y, g.horizontal, style);
        put(x, y1, g.horizontal, style);
    }
    for (int y = r.y + 1; y < y1; ++y) {
        put(r.x, y, g.vertical, style);
        put(x1, y, g.vertical, style);
    }
    put(r.x, r.y, g.topLeft, style);
    put(x1, r.y, g.topRight, style);
    put(r.x, y1, g.bottomLeft, style);
    put(x1, y1, g.bottomRight, style);
}

std::string FrameBuffer::rowText(int y) const {
    std::string out;
    if (y < 0 || y >= height_) {
        return out;
    }
    for (int x = 0; x < width_; ++x) {
        out += encodeUtf8(at(x, y).glyph);
    }
    return out;
}

std::vector<std::string> FrameBuffer::toText() const {
    std::vector<std::string> rows;
    rows.reserve(static_cast<std::size_t>(height_));
    for (int y = 0; y < height_; ++y) {
        rows.push_back(rowText(y));
    }
    return rows;
}

} // namespace dodge::ui
