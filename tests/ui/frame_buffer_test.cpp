// FrameBuffer: clipping, text, boxes, UTF-8.
#include "dodge/ui/frame_buffer.hpp"

#include <doctest/doctest.h>
#include <string>
#include <vector>

using dodge::ui::BoxGlyphs;
using dodge::ui::FrameBuffer;
using dodge::ui::Rect;

using Rows = std::vector<std::string>;

TEST_CASE("FrameBuffer starts blank and renders rows as text") {
    FrameBuffer b(4, 2);
    CHECK(b.toText() == Rows{"    ", "    "});
    b.put(0, 0, U'a');
    b.put(3, 1, U'z');
    CHECK(b.toText() == Rows{"a   ", "   z"});
}

TEST_CASE("FrameBuffer never writes outside its grid") {
    FrameBuffer b(3, 2);
    b.put(-1, 0, U'x');
    b.put(3, 0, U'x');
    b.put(0, -1, U'x');
    b.put(0, 2, U'x');
    b.put(1000000, -1000000, U'x');
    CHECK(b.toText() == Rows{"   ", "   "});
    CHECK(b.at(-5, 7).glyph == U' ');

    SUBCASE("text is clipped on both sides and reports its full width") {
        CHECK(b.text(-2, 0, "abcdef") == 6);
        CHECK(b.toText() == Rows{"cde", "   "});
    }
    SUBCASE("text honours maxColumns") {
        CHECK(b.text(0, 1, "abcdef", {}, 2) == 2);
        CHECK(b.toText() == Rows{"   ", "ab "});
    }
    SUBCASE("fill and box are clipped") {
        b.fill({-5, -5, 100, 100}, U'#');
        CHECK(b.toText() == Rows{"###", "###"});
        FrameBuffer c(5, 3);
        c.box({1, 1, 10, 10}, BoxGlyphs::ascii());
        CHECK(c.toText() == Rows{"     ", " +---", " |   "});
    }
}

TEST_CASE("FrameBuffer draws a box border") {
    FrameBuffer b(5, 4);
    b.box({0, 0, 5, 4}, BoxGlyphs::ascii());
    CHECK(b.toText() == Rows{"+---+", "|   |", "|   |", "+---+"});
    FrameBuffer u(3, 2);
    u.box({0, 0, 3, 2}, BoxGlyphs::unicode());
    CHECK(u.toText() == Rows{"┌─┐", "└─┘"});
}

TEST_CASE("A clip rectangle keeps drawing inside a panel") {
    FrameBuffer b(6, 3);
    b.setClip({2, 1, 3, 1});
    b.fill(b.bounds(), U'x');
    b.text(0, 1, "abcdef");
    b.resetClip();
    b.put(0, 0, U'o');
    CHECK(b.toText() == Rows{"o     ", "  cde ", "      "});
}

TEST_CASE("Degenerate sizes are safe") {
    FrameBuffer zero(0, 0);
    zero.put(0, 0, U'x');
    zero.text(0, 0, "hello");
    zero.box({0, 0, 3, 3}, BoxGlyphs::ascii());
    CHECK(zero.toText().empty());
    FrameBuffer neg(-3, -3);
    CHECK(neg.width() == 0);
    FrameBuffer one(1, 1);
    one.box({0, 0, 1, 1}, BoxGlyphs::ascii());
    CHECK(one.toText() == Rows{"+"});
}

TEST_CASE("UTF-8 text takes one column per code point") {
    FrameBuffer b(4, 1);
    CHECK(b.text(0, 0, "a·▒b") == 4);
    CHECK(b.at(1, 0).glyph == U'\u00b7');
    CHECK(b.at(2, 0).glyph == U'\u2592');
    CHECK(b.rowText(0) == "a·▒b");
    CHECK(dodge::ui::decodeUtf8("\xff") == std::u32string(1, U'\uFFFD'));
    CHECK(dodge::ui::decodeUtf8("\xe2\x94") == std::u32string(1, U'\uFFFD'));
}

TEST_CASE("intersect") {
    CHECK(dodge::ui::intersect({0, 0, 4, 4}, {2, 2, 4, 4}) == Rect{2, 2, 2, 2});
    CHECK(dodge::ui::intersect({0, 0, 2, 2}, {2, 0, 2, 2}).empty());
}
