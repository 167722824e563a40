/**
 * What the interactive loops need of a screen: its size, presenting a frame, waiting for and
 * reading keys, leaving and resuming. ui::Terminal implements it with curses; tests implement it
 * with a fake that feeds scripted keys and records every frame (tests/support/fake_screen.hpp),
 * the way Brogue's null platform makes its game loop testable.
 */
#pragma once

#include "dodge/ui/frame_buffer.hpp"

#include <csignal>

namespace dodge::ui {

enum class WaitResult {
    Input,       ///< input is ready: call readKey() until it returns kNoKey
    Timeout,     ///< the timeout passed with no input
    Interrupted, ///< a signal arrived (check the SignalGuard; a resize shows up as a key)
    Closed,      ///< the input is gone (pty closed, EOF): end the game
};

/** readKey()'s "nothing pending". */
inline constexpr int kNoKey = -1;

class Screen {
public:
    virtual ~Screen() = default;
    Screen(const Screen&) = delete;
    Screen& operator=(const Screen&) = delete;

    /** Columns and rows now (a resize changes them, then delivers key::kResize). */
    virtual int width() const = 0;
    virtual int height() const = 0;
    /** Unicode glyphs are safe: UTF-8 codeset and not forced to ASCII. */
    virtual bool unicode() const = 0;
    virtual bool color() const = 0;

    /** Show a frame (cells beyond the screen's size are not shown). */
    virtual void present(const FrameBuffer& frame) = 0;
    /**
     * Block until input is ready, a signal arrives or timeoutMs passes (negative = no timeout).
     * `mask` is the signal mask to wait under; nullptr keeps the current one.
     */
    virtual WaitResult wait(int timeoutMs, const sigset_t* mask) = 0;
    /** The next pending key (see key_map.hpp for codes) without blocking; kNoKey when none. */
    virtual int readKey() = 0;
    /** The input hung up or kept returning end-of-file: the game should end. */
    virtual bool inputClosed() const = 0;

    /** Leave the screen for good (idempotent). */
    virtual void restore() = 0;
    /** Before stopping the process (^Z): leave the screen but keep it resumable. */
    virtual void suspend() = 0;
    /** After SIGCONT: the screen comes back on the next present, fully repainted. */
    virtual void resume() = 0;

protected:
    Screen() = default;
};

} // namespace dodge::ui
