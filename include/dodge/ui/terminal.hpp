/** The curses ui::Screen: checks, setup and restore, presenting frames, waiting for keys. */
#pragma once

#include "dodge/core/result.hpp"
#include "dodge/ui/frame_buffer.hpp"
#include "dodge/ui/screen.hpp"

#include <csignal>
#include <memory>
#include <string>

namespace dodge::ui {

enum class ColorMode { Auto, Always, Never };

struct TerminalOptions {
    /** Auto: colour when the terminal has it and NO_COLOR is unset or empty; Always ignores
     *  NO_COLOR (still needs has_colors()); Never is monochrome. */
    ColorMode color = ColorMode::Auto;
    /** Force ASCII glyphs even under a UTF-8 locale. */
    bool ascii = false;
};

/**
 * The only code that includes curses (ncursesw). One instance at a time. Construction through
 * open() checks the terminal first and never exits or prints: on failure it returns a one-line
 * reason that points to --headless. The destructor (and restore()) put the terminal back
 * as it was (modes, cursor, main screen); a crash handler for SIGSEGV/SIGABRT/SIGBUS/SIGFPE/SIGILL
 * restores the saved tty modes and leaves the alternate screen before the crash proceeds.
 */
class Terminal final : public Screen {
public:
    /** "" when stdin/stdout are ttys and TERM is set, not "dumb" and known to terminfo. */
    static std::string checkUsable();
    /** setlocale(LC_ALL, "") (LC_NUMERIC stays "C"), checkUsable(), then curses setup. */
    static core::Result<std::unique_ptr<Terminal>> open(const TerminalOptions& options);

    ~Terminal() override;
    Terminal(const Terminal&) = delete;
    Terminal& operator=(const Terminal&) = delete;

    /** Leave curses mode for good (idempotent; the destructor calls it). */
    void restore() override;

    int width() const override;
    int height() const override;
    /** Unicode glyphs are safe: UTF-8 codeset and not forced to ASCII. */
    bool unicode() const override { return unicode_; }
    bool color() const override { return color_; }

    /**
     * Show a frame: erase, draw every cell, one wnoutrefresh + doupdate. A frame identical to the
     * last one is skipped. After a resize or resume the whole screen is repainted (clearok).
     */
    void present(const FrameBuffer& frame) override;
    /** Repaint everything on the next present (after a resize, ^Z/fg, or a garbled screen). */
    void forceRedraw() { forceRedraw_ = true; }

    /**
     * Block until input is ready, a signal arrives or timeoutMs passes (negative = no timeout).
     * `mask` is the signal mask to wait under (SignalGuard::waitMask()); nullptr keeps the
     * current one. No busy waiting: this sleeps in ppoll(2).
     */
    WaitResult wait(int timeoutMs, const sigset_t* mask) override;
    /** The next pending key (see key_map.hpp for codes) without blocking; kNoKey when none. */
    int readKey() override;
    /** The input hung up or kept returning end-of-file: the game should end. */
    bool inputClosed() const override { return closed_; }

    /** Before stopping the process (^Z): leave curses mode but keep it resumable. */
    void suspend() override;
    /** After SIGCONT: curses mode comes back on the next present, fully repainted. */
    void resume() override { forceRedraw_ = true; }

private:
    Terminal() = default;
    struct Impl;
    std::unique_ptr<Impl> impl_;
    bool unicode_ = false;
    bool color_ = false;
    bool forceRedraw_ = true;
    bool closed_ = false;
    bool restored_ = false;
    bool expectInput_ = false; ///< wait() said input is ready and readKey() has not seen any
    bool hangup_ = false;
    int emptyReads_ = 0;
};

} // namespace dodge::ui
