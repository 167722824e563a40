// The game's fixed key map.
#include "dodge/ui/key_map.hpp"

#include "dodge/ui/frame_buffer.hpp"

namespace dodge::ui {

using core::Dir;

KeyAction mapKey(int k) {
    switch (k) {
    case key::kUp:
    case 'w':
    case 'k':
        return {Action::Move, Dir::N};
    case key::kDown:
    case 's':
    case 'j':
        return {Action::Move, Dir::S};
    case key::kLeft:
    case 'a':
    case 'h':
        return {Action::Move, Dir::W};
    case key::kRight:
    case 'd':
    case 'l':
        return {Action::Move, Dir::E};
    case ' ':
        return {Action::Throw, Dir::None};
    case 'p':
    case key::kEscape:
        return {Action::Pause, Dir::None};
    case '?':
        return {Action::Help, Dir::None};
    case 'q':
        return {Action::Quit, Dir::None};
    case key::kEnter:
    case '\r':
        return {Action::Enter, Dir::None};
    case key::kResize:
        return {Action::Resize, Dir::None};
    default:
        break;
    }
    return {Action::Other, Dir::None};
}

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
