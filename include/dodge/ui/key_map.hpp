/** Key codes the terminal reports, and what the game does with each. No curses here. */
#pragma once

#include "dodge/core/geometry.hpp"

#include <string>

namespace dodge::ui {

/**
 * Keys are ints: a printable key is its character code (Unicode code point); special keys get
 * codes above the Unicode range so they never collide with a character. Terminal translates
 * curses' KEY_* codes into these, so nothing outside terminal.cpp sees curses constants.
 */
namespace key {
inline constexpr int kEscape = 27;
inline constexpr int kEnter = '\n'; ///< Enter, Return (CR and LF) and the keypad Enter
inline constexpr int kSpecial = 0x110000;
inline constexpr int kUp = kSpecial + 1;
inline constexpr int kDown = kSpecial + 2;
inline constexpr int kLeft = kSpecial + 3;
inline constexpr int kRight = kSpecial + 4;
inline constexpr int kResize = kSpecial + 5; ///< the terminal changed size (curses KEY_RESIZE)
inline constexpr int kBackspace = kSpecial + 6;
inline constexpr int kUnknown = kSpecial + 7; ///< any other function key
inline constexpr int kF1 = kSpecial + 0x100;  ///< kF1 + n - 1 is Fn
} // namespace key

/** What a key means to the loop; Other keys go to the session (Session::handleKey). */
enum class Action { None, Move, Throw, Pause, Help, Quit, Enter, Resize, Other };

struct KeyAction {
    Action action = Action::None;
    core::Dir dir = core::Dir::None; ///< for Action::Move
};

/**
 * The fixed key map (the Game rows of ui/key_table.hpp): arrows, w a s d and h j k l move (lower
 * case only, so capitals stay free for the session), space throws, p and ESC pause, ? helps,
 * q quits, Enter starts the next match.
 */
KeyAction mapKey(int key);

/** A short printable name for a key ("up", "space", "x"), for messages. */
std::string keyName(int key);

} // namespace dodge::ui
