// Terminal: the one curses user. Checks, setup/restore, colour pairs, present, ppoll-based wait.
#include "dodge/ui/terminal.hpp"

#include "dodge/ui/key_map.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <clocale>
#include <cstdlib>
#include <cstring>
#include <langinfo.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#ifndef NCURSES_WIDECHAR
#define NCURSES_WIDECHAR 1
#endif
#include <curses.h>
// term.h defines a macro for every terminfo capability name: keep it last.
#include <term.h>

namespace dodge::ui {

namespace {

const char* const kHeadlessHint = "; to play without a screen use --headless (see --help)";

// --- Crash path: async-signal-safe restore of the tty modes and the main screen. -------------

struct termios gSavedModes {};
bool gHaveModes = false;
char gExitSeq[512];
std::size_t gExitLen = 0;
constexpr std::array<int, 5> kCrashSignals{SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL};
std::array<struct sigaction, 5> gOldCrash{};
bool gCrashInstalled = false;

extern "C" void onCrash(int sig) {
    if (gHaveModes) {
        tcsetattr(STDIN_FILENO, TCSANOW, &gSavedModes);
    }
    if (gExitLen > 0) {
        [[maybe_unused]] const ssize_t n = write(STDOUT_FILENO, gExitSeq, gExitLen);
    }
    for (std::size_t i = 0; i < kCrashSignals.size(); ++i) {
        if (kCrashSignals[i] == sig) {
            sigaction(sig, &gOldCrash[i], nullptr);
        }
    }
    raise(sig);
}

void appendCap(const char* name) {
    char* s = tigetstr(const_cast<char*>(name));
    if (s == nullptr || s == reinterpret_cast<char*>(-1)) {
        return;
    }
    const std::size_t n = std::strlen(s);
    if (gExitLen + n < sizeof gExitSeq) {
        std::memcpy(gExitSeq + gExitLen, s, n);
        gExitLen += n;
    }
}

void installCrashHandlers() {
    gExitLen = 0;
    appendCap("sgr0");
    appendCap("cnorm");
    appendCap("rmkx");
    appendCap("rmcup");
    for (std::size_t i = 0; i < kCrashSignals.size(); ++i) {
        struct sigaction sa {};
        sa.sa_handler = onCrash;
        sigemptyset(&sa.sa_mask);
        sigaction(kCrashSignals[i], &sa, &gOldCrash[i]);
    }
    gCrashInstalled = true;
}

void removeCrashHandlers() {
    if (!gCrashInstalled) {
        return;
    }
    for (std::size_t i = 0; i < kCrashSignals.size(); ++i) {
        sigaction(kCrashSignals[i], &gOldCrash[i], nullptr);
    }
    gCrashInstalled = false;
}

short curses(Color c, bool defaultOk, bool background) {
    switch (c) {
    case Color::Default:
        return defaultOk ? short{-1} : (background ? COLOR_BLACK : COLOR_WHITE);
    case Color::Black:
        return COLOR_BLACK;
    case Color::Red:
        return COLOR_RED;
    case Color::Green:
        return COLOR_GREEN;
    case Color::Yellow:
        return COLOR_YELLOW;
    case Color::Blue:
        return COLOR_BLUE;
    case Color::Magenta:
        return COLOR_MAGENTA;
    case Color::Cyan:
        return COLOR_CYAN;
    case Color::White:
        return COLOR_WHITE;
    }
    return -1;
}

int translate(int r, wint_t wch) {
    if (r == KEY_CODE_YES) {
        switch (wch) {
        case KEY_UP:
            return key::kUp;
        case KEY_DOWN:
            return key::kDown;
        case KEY_LEFT:
            return key::kLeft;
        case KEY_RIGHT:
            return key::kRight;
        case KEY_RESIZE:
            return key::kResize;
        case KEY_ENTER:
            return key::kEnter;
        case KEY_BACKSPACE:
            return key::kBackspace;
        default:
            break;
        }
        if (wch >= static_cast<wint_t>(KEY_F(1)) && wch <= static_cast<wint_t>(KEY_F(63))) {
            return key::kF1 + static_cast<int>(wch - static_cast<wint_t>(KEY_F(1)));
        }
        return key::kUnknown;
    }
    if (wch == '\r' || wch == '\n') {
        return key::kEnter;
    }
    if (wch == 127 || wch == 8) {
        return key::kBackspace;
    }
    return static_cast<int>(wch);
}

} // namespace

struct Terminal::Impl {
    SCREEN* screen = nullptr;
    bool defaultColors = false;
    /** Colour pair per (fg, bg): 0 = not allocated yet, -1 = out of pairs (use pair 0). */
    std::array<short, 81> pairs{};
    short nextPair = 1;
    FrameBuffer last;
    bool haveLast = false;

    short pairFor(Style st) {
        const std::size_t idx =
            static_cast<std::size_t>(st.fg) * 9 + static_cast<std::size_t>(st.bg);
        if (st.fg == Color::Default && st.bg == Color::Default) {
            return 0;
        }
        if (pairs[idx] == 0) {
            if (nextPair < COLOR_PAIRS && nextPair < 32767 &&
                init_pair(nextPair,
                          curses(st.fg, defaultColors, false),
                          curses(st.bg, defaultColors, true)) == OK) {
                pairs[idx] = nextPair++;
            } else {
                pairs[idx] = -1;
            }
        }
        return pairs[idx] < 0 ? short{0} : pairs[idx];
    }
};

std::string Terminal::checkUsable() {
    if (isatty(STDIN_FILENO) == 0) {
        return std::string("standard input is not a terminal") + kHeadlessHint;
    }
    if (isatty(STDOUT_FILENO) == 0) {
        return std::string("standard output is not a terminal") + kHeadlessHint;
    }
    const char* term = std::getenv("TERM");
    if (term == nullptr || *term == '\0') {
        return std::string("TERM is not set") + kHeadlessHint;
    }
    if (std::strcmp(term, "dumb") == 0) {
        return std::string("TERM=dumb cannot show the game") + kHeadlessHint;
    }
    int err = 0;
    if (setupterm(term, STDOUT_FILENO, &err) != OK) {
        std::string why =
            err == -1  ? "the terminfo database was not found"
            : err == 1 ? std::string("TERM=") + term + " is a hardcopy terminal"
                       : std::string("unknown terminal type TERM=") + term + " (no terminfo entry)";
        return why + kHeadlessHint;
    }
    del_curterm(cur_term);
    return "";
}

core::Result<std::unique_ptr<Terminal>> Terminal::open(const TerminalOptions& options) {
    std::setlocale(LC_ALL, "");
    // Curses needs the user's character set; numbers printed or saved later must not change
    // their decimal point with the user's locale.
    std::setlocale(LC_NUMERIC, "C");
    if (std::string why = checkUsable(); !why.empty()) {
        return core::Status::fail(std::move(why));
    }
    std::unique_ptr<Terminal> t(new Terminal());
    t->impl_ = std::make_unique<Impl>();
    gHaveModes = tcgetattr(STDIN_FILENO, &gSavedModes) == 0;

    SCREEN* screen = newterm(std::getenv("TERM"), stdout, stdin);
    if (screen == nullptr) {
        t->restored_ = true;
        return core::Status::fail(std::string("cannot initialise the terminal") + kHeadlessHint);
    }
    t->impl_->screen = screen;
    set_term(screen);
    installCrashHandlers();

    cbreak();
    noecho();
    nonl();
    intrflush(stdscr, FALSE);
    keypad(stdscr, TRUE);
    nodelay(stdscr, TRUE); // readKey never blocks; wait() does the blocking, in ppoll
    leaveok(stdscr, TRUE);
    curs_set(0);
    if (std::getenv("ESCDELAY") == nullptr) {
        set_escdelay(25); // long enough for arrow keys over SSH, short enough to feel instant
    }

    const char* noColor = std::getenv("NO_COLOR");
    const bool noColorSet = noColor != nullptr && *noColor != '\0';
    const bool want =
        options.color == ColorMode::Always || (options.color == ColorMode::Auto && !noColorSet);
    if (want && has_colors()) {
        start_color();
        t->impl_->defaultColors = use_default_colors() == OK;
        t->color_ = COLORS >= 8;
    }

    const char* codeset = nl_langinfo(CODESET);
    const bool utf8 = codeset != nullptr &&
                      (std::strcmp(codeset, "UTF-8") == 0 || std::strcmp(codeset, "utf8") == 0);
    t->unicode_ = utf8 && !options.ascii;
    return t;
}

Terminal::~Terminal() {
    restore();
}

void Terminal::restore() {
    if (restored_) {
        return;
    }
    restored_ = true;
    if (impl_ && impl_->screen != nullptr) {
        curs_set(1);
        endwin();
        delscreen(impl_->screen);
        impl_->screen = nullptr;
    }
    removeCrashHandlers();
}

int Terminal::width() const {
    return restored_ ? 0 : getmaxx(stdscr);
}
int Terminal::height() const {
    return restored_ ? 0 : getmaxy(stdscr);
}

void Terminal::present(const FrameBuffer& frame) {
    if (restored_) {
        return;
    }
    if (!forceRedraw_ && impl_->haveLast && impl_->last == frame) {
        return;
    }
    const int h = std::min(height(), frame.height());
    const int w = std::min(width(), frame.width());
    werase(stdscr);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Cell& c = frame.at(x, y);
            if (c.glyph == U' ' && c.style == Style{}) {
                continue; // erase already left a blank
            }
            attr_t attrs = A_NORMAL;
            if ((c.style.attrs & kBold) != 0) {
                attrs |= A_BOLD;
            }
            if ((c.style.attrs & kReverse) != 0) {
                attrs |= A_REVERSE;
            }
            if ((c.style.attrs & kDim) != 0) {
                attrs |= A_DIM;
            }
            const short pair = color_ ? impl_->pairFor(c.style) : short{0};
            wchar_t wc[2] = {static_cast<wchar_t>(c.glyph), L'\0'};
            if (c.glyph < 0x20 || c.glyph == 0x7f || (!unicode_ && c.glyph > 0x7e)) {
                wc[0] = L'?';
            }
            cchar_t cc;
            setcchar(&cc, wc, attrs, pair, nullptr);
            mvwadd_wch(stdscr, y, x, &cc); // ERR at the bottom-right corner is harmless
        }
    }
    if (forceRedraw_) {
        clearok(curscr, TRUE);
        forceRedraw_ = false;
    }
    wnoutrefresh(stdscr);
    doupdate();
    impl_->last = frame;
    impl_->haveLast = true;
}

WaitResult Terminal::wait(int timeoutMs, const sigset_t* mask) {
    if (closed_) {
        return WaitResult::Closed;
    }
    struct pollfd p {};
    p.fd = STDIN_FILENO;
    p.events = POLLIN;
    struct timespec ts {};
    if (timeoutMs >= 0) {
        ts.tv_sec = timeoutMs / 1000;
        ts.tv_nsec = static_cast<long>(timeoutMs % 1000) * 1000000L;
    }
    const int r = ppoll(&p, 1, timeoutMs >= 0 ? &ts : nullptr, mask);
    if (r < 0) {
        if (errno == EINTR) {
            return WaitResult::Interrupted;
        }
        closed_ = true;
        return WaitResult::Closed;
    }
    if (r == 0) {
        return WaitResult::Timeout;
    }
    if ((p.revents & POLLNVAL) != 0) {
        closed_ = true;
        return WaitResult::Closed;
    }
    if ((p.revents & (POLLHUP | POLLERR)) != 0) {
        hangup_ = true;
        if ((p.revents & POLLIN) == 0) {
            closed_ = true;
            return WaitResult::Closed;
        }
    }
    expectInput_ = true;
    return WaitResult::Input;
}

int Terminal::readKey() {
    if (restored_ || closed_) {
        return kNoKey;
    }
    wint_t wch = 0;
    errno = 0;
    const int r = wget_wch(stdscr, &wch);
    if (r == ERR) {
        // Input was ready but nothing came: end of file or an I/O error on a closed pty.
        if (expectInput_) {
            expectInput_ = false;
            if (errno == EIO || hangup_ || ++emptyReads_ >= 3) {
                closed_ = true;
            }
        }
        return kNoKey;
    }
    expectInput_ = false;
    emptyReads_ = 0;
    const int k = translate(r, wch);
    if (k == key::kResize) {
        forceRedraw_ = true;
    }
    return k;
}

void Terminal::suspend() {
    if (restored_) {
        return;
    }
    def_prog_mode();
    endwin();
    forceRedraw_ = true;
}

} // namespace dodge::ui
