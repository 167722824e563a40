// The game's fixed key map.
#include "dodge/ui/key_map.hpp"

#include "dodge/ui/frame_buffer.hpp"

namespace dodge::ui {

// mapKey() is made from the key table: src/ui/key_table.cpp.

std::string keyName(int k) {
    switch (k) {
    case key::kEscape:
        return "ESC";
    case key::kEnter:
    case '\r':
        return "Enter";
    case ' ':
        return "space";
    case '\t':
        return "Tab";
    case key::kUp:
        return "up";
    case key::kDown:
        return "down";
    case key::kLeft:
        return "left";
    case key::kRight:
        return "right";
    case key::kResize:
        return "resize";
    case key::kBackspace:
        return "backspace";
    default:
        break;
    }
    if (k >= key::kF1 && k < key::kF1 + 64) {
        std::string f = "F"; // (not "F" + string: GCC's -O3 -Wrestrict false positive)
        f += std::to_string(k - key::kF1 + 1);
        return f;
    }
    if (k > ' ' && k < key::kSpecial && k != 127) {
        return encodeUtf8(static_cast<char32_t>(k));
    }
    if (k >= 0 && k < ' ') {
        std::string caret = "^";
        caret += static_cast<char>('@' + k);
        return caret;
    }
    std::string other = "key ";
    other += std::to_string(k);
    return other;
}

} // namespace dodge::ui
