// The interactive loop: fixed ticks from a steady deadline, keys drained each wake, one frame each.
#include "dodge/app/play.hpp"

#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/pane_keys.hpp"
#include "dodge/app/session.hpp"
#include "dodge/ui/debug_pane.hpp"
#include "dodge/ui/frame_buffer.hpp"
#include "dodge/ui/key_map.hpp"
#include "dodge/ui/key_table.hpp"
#include "dodge/ui/layout.hpp"
#include "dodge/ui/renderer.hpp"
#include "dodge/ui/signals.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace dodge::app {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

/** Largest frame we allocate; a bigger terminal just shows the top-left of the screen. */
constexpr int kMaxFrameSide = 4096;

Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/** Milliseconds from now until t, rounded up so we never wake just before a deadline. */
int msUntil(Clock::time_point t, Clock::time_point now) {
    if (t <= now) {
        return 0;
    }
    const auto ms = std::chrono::ceil<milliseconds>(t - now).count();
    return static_cast<int>(std::min<long long>(ms, 24LL * 3600 * 1000));
}

/** The loop's own state besides the session. */
class Loop {
public:
    Loop(Session& session,
         const PlayOptions& options,
         ui::Screen& term,
         PlaySignals& signals,
         PlayClock clock)
        : session_(session), options_(options), term_(term), signals_(signals),
          now_(clock ? std::move(clock) : PlayClock([] { return Clock::now(); })),
          renderer_(term.unicode() ? ui::Glyphs::makeUnicode() : ui::Glyphs::makeAscii()),
          pane_(term.unicode(), term.color()) {
        const double tps = std::isfinite(options.tps) && options.tps > 0
                               ? std::clamp(options.tps, 0.01, 1000.0)
                               : 10.0;
        tps_ = tps;
        tick_ = seconds(1.0 / tps);
        baseTick_ = tick_;
        nextMatchDelay_ = seconds(std::max(0.0, options.nextMatchDelay));
        flashFor_ = seconds(std::max(0.0, options.flashSeconds));
        intro_ = options.intro;
        if (options.countdownSeconds > 0 && std::isfinite(options.countdownSeconds) &&
            !session.watching()) {
            // The keyboard plays: no tick before the player's first key and a 3-2-1 (the intro
            // card, when shown, is that first key's wait).
            gate_ = StartGate(seconds(std::min(options.countdownSeconds, 60.0)), !intro_);
        }
        idlePause_ = options.idlePauseSeconds > 0 && std::isfinite(options.idlePauseSeconds)
                         ? std::optional<Clock::duration>(seconds(options.idlePauseSeconds))
                         : std::nullopt;
    }

    PlayResult run();

private:
    enum class KeyResult { Continue, Quit };

    /** Something the player sees holds the world (a pause, help, a prompt, a card). */
    bool held() const {
        return paused_ || help_ || intro_ || confirmQuit_ || confirmReset_ || tooSmall_ ||
               view_.stepping();
    }
    /** The world must not tick: held, or the start gate (first key, countdown) holds it. */
    bool blocked() const { return held() || gate_.holding(); }
    KeyResult handleKey(int key, Clock::time_point now);
    /** Watch mode's keys (< > speed, o one tick); false when `key` is not one of them. */
    bool handleWatchKey(int key, Clock::time_point now);
    /** One tick of the session and what it has to say. */
    void tickOnce(Clock::time_point now);
    /** Watch mode speeds: multiples of --tps, 0 = as fast as the terminal draws. */
    static constexpr std::array<int, 6> kSpeeds{1, 2, 4, 8, 16, 0};
    /** The debug pane's keys; false when `key` is not one of them (now). */
    bool handlePaneKey(int key, Clock::time_point now);
    void drawPane(ui::FrameBuffer& buf, const ui::Layout& layout);
    KeyResult requestQuit();
    void startNextMatch();
    void flash(std::string text, Clock::time_point now);
    void draw(Clock::time_point now);
    /** The help's lines after the loop's own keys: the legend, the session's, the pane's. */
    std::vector<ui::HelpLine> helpLines() const;

    Session& session_;
    const PlayOptions& options_;
    ui::Screen& term_;
    PlaySignals& signals_;
    PlayClock now_; ///< the time (steady_clock's, or a test's fake clock)
    ui::Renderer renderer_;
    ui::DebugPane pane_;
    agent::DebugView view_;
    bool paneOpen_ = false;
    ui::FrameBuffer frame_;
    double tps_ = 10.0;
    Clock::duration tick_{};
    Clock::duration baseTick_{}; ///< 1 / --tps; tick_ is this over the watch speed
    std::size_t speed_ = 0;      ///< index into kSpeeds
    bool speedChanged_ = false;
    bool stepOnce_ = false;
    Clock::duration nextMatchDelay_{};
    Clock::duration flashFor_{};

    bool paused_ = false;
    bool help_ = false;
    int helpPage_ = 0; ///< the help's page while help_ (? turns it)
    bool confirmQuit_ = false;
    std::string quitReason_; ///< why quitting would lose learning (the failed save's error)
    bool confirmReset_ = false;
    bool intro_ = false; ///< the "how to play" card, until a key is pressed
    StartGate gate_;     ///< the fair start: first key, then 3-2-1 (off in watch mode)
    bool tooSmall_ = false;
    std::string flash_;
    Clock::time_point flashUntil_{};
    std::optional<Clock::time_point> nextMatchAt_; ///< set while a match is over
    std::optional<Clock::duration> idlePause_;     ///< PlayOptions::idlePauseSeconds, if any
    /** The idle pause applies: the keyboard plays (a bot watched needs nobody at the keys). */
    bool idlePause() const { return idlePause_ && !session_.watching(); }
    Clock::time_point lastKeyAt_{};
    bool idleFlash_ = false; ///< the flash is the idle pause's (cleared by the next key)
};

void Loop::flash(std::string text, Clock::time_point now) {
    flash_ = std::move(text);
    flashUntil_ = now + flashFor_;
}

void Loop::startNextMatch() {
    session_.startNextMatch();
    session_.keyboard().clear();
    nextMatchAt_.reset();
}

Loop::KeyResult Loop::requestQuit() {
    if (session_.unsavedLearning()) {
        // A failed save may work now (the folder is writable again): retry first, ask only if
        // the retry fails, saying why.
        quitReason_.clear();
        if (const core::Status why = session_.retrySave(); !why) {
            quitReason_ = why.message();
        } else {
            return KeyResult::Quit;
        }
        confirmQuit_ = true;
        session_.keyboard().clear();
        return KeyResult::Continue;
    }
    return KeyResult::Quit;
}

Loop::KeyResult Loop::handleKey(int key, Clock::time_point now) {
    using ui::Action;
    const ui::KeyAction a = ui::mapKey(key);
    if (a.action == Action::Resize) {
        return KeyResult::Continue; // the terminal repaints; the next frame uses the new size
    }
    if (confirmQuit_) {
        if (key == 'y' || key == 'Y') {
            return KeyResult::Quit;
        }
        confirmQuit_ = false; // any other key cancels
        return KeyResult::Continue;
    }
    if ((intro_ || gate_.awaitingKey()) && !tooSmall_) {
        if (a.action == Action::Quit) {
            return requestQuit(); // the card says "q quit"
        }
        // Any other key starts the game (and is not also a move or a throw).
        intro_ = false;
        gate_.keyPressed();
        session_.keyboard().clear();
        return KeyResult::Continue;
    }
    if (confirmReset_) {
        // X asks first: only y resets (a stray capital X in typed text must not wipe anything).
        confirmReset_ = false;
        flash(key == 'y' || key == 'Y' ? session_.resetLearning()
                                       : std::string("nothing was reset"),
              now);
        return KeyResult::Continue;
    }
    if (tooSmall_) {
        return a.action == Action::Quit ? requestQuit() : KeyResult::Continue;
    }
    if (view_.stepping() && a.action == Action::Move) {
        // The game is paused in step mode: the movement keys move the pane's cursor.
        view_.moveCursor(a.dir, *session_.npc(), session_.world());
        return KeyResult::Continue;
    }
    if (a.action == Action::Other && handlePaneKey(key, now)) {
        return KeyResult::Continue;
    }
    const bool playing = !paused_ && !help_ && !gate_.holding() && !session_.world().matchOver;
    switch (a.action) {
    case Action::Quit:
        return requestQuit();
    case Action::Help:
        if (help_) {
            // ? turns the page while there is one (80x24 does not hold every key), then closes.
            ui::Hud h;
            h.sessionKeys = helpLines();
            if (++helpPage_ >= ui::Renderer::helpPageCount(frame_, h)) {
                help_ = false;
            }
        } else {
            help_ = true;
            helpPage_ = 0;
        }
        session_.keyboard().clear();
        break;
    case Action::Pause:
        if (help_) {
            help_ = false; // p and ESC also close the help
        } else {
            paused_ = !paused_;
            session_.keyboard().clear();
        }
        break;
    case Action::Enter:
        if (help_) {
            help_ = false;
        } else if (session_.world().matchOver) {
            paused_ = false;
            startNextMatch();
        }
        break;
    case Action::Move:
        if (playing) {
            session_.keyboard().pressMove(a.dir); // the last move before the tick wins
        }
        break;
    case Action::Throw:
        if (playing) {
            session_.keyboard().pressThrow();
        }
        break;
    case Action::Other:
        if (session_.watching() && handleWatchKey(key, now)) {
            break;
        }
        if (ui::sessionCommand(key) == ui::SessionCommand::Reset) {
            confirmReset_ = true;
            session_.keyboard().clear();
            break;
        }
        if (std::optional<std::string> msg = session_.handleKey(key)) {
            flash(std::move(*msg), now);
        }
        break;
    case Action::None:
    case Action::Resize:
        break;
    }
    return KeyResult::Continue;
}

bool Loop::handleWatchKey(int key, Clock::time_point now) {
    const ui::WatchCommand command = ui::watchCommand(key);
    if (command == ui::WatchCommand::Faster || command == ui::WatchCommand::Slower) {
        if (command == ui::WatchCommand::Faster && speed_ + 1 < kSpeeds.size()) {
            ++speed_;
        } else if (command == ui::WatchCommand::Slower && speed_ > 0) {
            --speed_;
        }
        const int k = kSpeeds[speed_];
        tick_ = k == 0 ? Clock::duration::zero() : baseTick_ / k;
        speedChanged_ = true;
        flash(k == 0 ? std::string("watch speed: as fast as the terminal draws")
                     : "watch speed: " + std::to_string(k) + "x",
              now);
        return true;
    }
    if (command == ui::WatchCommand::Step) {
        stepWhilePaused(paused_, stepOnce_, [&](std::string m) { flash(std::move(m), now); });
        return true;
    }
    return false;
}

void Loop::tickOnce(Clock::time_point now) {
    const bool trained = session_.npc()->hasPolicy();
    session_.tick();
    if (std::optional<std::string> msg = session_.takeFlash()) {
        flash(std::move(*msg), now);
    }
    if (!trained && session_.npc()->hasPolicy()) {
        // The moment training ends must be seen: a banner that stays three times as long.
        flash("TRAINING OVER: the NPC now plays what it learned (" + session_.modeName() + ")",
              now);
        flashUntil_ = now + 3 * flashFor_;
    }
}

bool Loop::handlePaneKey(int key, Clock::time_point now) {
    using ui::PaneCommand;
    agent::LearningNpc& npc = *session_.npc();
    const core::World& world = session_.world();
    auto needStep = [&] {
        if (!view_.stepping()) {
            flash("not in step mode: S enters it", now);
            return false;
        }
        return true;
    };
    const PaneCommand command = ui::paneCommand(key, paneOpen_);
    if (applyPaneViewCommand(
            command, view_, npc, world, [&](std::string m) { flash(std::move(m), now); })) {
        return true;
    }
    switch (command) {
    case PaneCommand::None:
        return false;
    case PaneCommand::Toggle:
        paneOpen_ = !paneOpen_;
        if (paneOpen_) {
            flash("debug pane: S steps value iteration, z level, n numbers, ? keys", now);
        } else if (view_.stepping()) {
            view_.leaveStep();
            flash("step mode off: play resumes", now);
        }
        break;
    case PaneCommand::Step:
        if (view_.stepping()) {
            view_.leaveStep();
            flash("step mode off: play resumes", now);
        } else {
            paneOpen_ = true;
            view_.enterStep(npc);
            session_.keyboard().clear();
            flash("step mode: . one sweep, G to convergence, 0 resets V, S leaves", now);
        }
        break;
    case PaneCommand::Sweep:
        if (needStep()) {
            view_.stepOnce();
        }
        break;
    case PaneCommand::Converge:
        if (needStep()) {
            const std::size_t n = view_.stepToConvergence();
            flash("ran " + std::to_string(n) + " sweeps", now);
        }
        break;
    case PaneCommand::ResetValues:
        if (needStep()) {
            view_.resetStep();
        }
        break;
    default: // the view commands, applied above
        break;
    }
    return true;
}

void Loop::drawPane(ui::FrameBuffer& buf, const ui::Layout& layout) {
    const agent::LearningNpc& npc = *session_.npc();
    ui::Rect r = layout.pane;
    if (r.empty()) {
        // No room beside or below the arena: overlay the right-hand side of the screen.
        const int w = std::min(buf.width(), std::max(ui::kPaneMinWidth + 2, buf.width() / 2));
        const ui::Rect over{buf.width() - w, ui::kStatusRows, w, buf.height() - ui::kStatusRows};
        buf.fill(over, U' ');
        for (int y = over.y; y < over.bottom(); ++y) {
            buf.put(over.x, y, renderer_.glyphs().border.vertical, {ui::Color::Cyan});
        }
        r = {over.x + 1, over.y, over.w - 1, over.h};
    }
    const ui::PaneExtras extras = paneExtras(session_, PaneOwner::Game);
    pane_.draw(buf, r, view_.snapshot(npc, session_.world()), extras);
}

std::vector<ui::HelpLine> Loop::helpLines() const {
    std::vector<ui::HelpLine> lines = renderer_.legend();
    for (const KeyHelp& k : session_.keyHelp()) {
        lines.push_back({k.keys, k.what});
    }
    for (const ui::HelpLine& k : ui::paneKeyHelp()) {
        lines.push_back(k);
    }
    return lines; // the watch keys come with session_.keyHelp() (the key table)
}

void Loop::draw(Clock::time_point now) {
    const int w = std::clamp(term_.width(), 0, kMaxFrameSide);
    const int h = std::clamp(term_.height(), 0, kMaxFrameSide);
    if (frame_.width() != w || frame_.height() != h) {
        frame_.reset(w, h);
    }
    ui::Hud hud;
    hud.mode = session_.modeName();
    hud.npcFsm = !session_.npc()->hasPolicy() || session_.npc()->mode() == agent::Mode::Fsm;
    hud.items = session_.statusItems();
    hud.intro = intro_;
    hud.pressKey = gate_.awaitingKey();
    hud.countdown = gate_.secondsLeft(now);
    if (help_) {
        hud.sessionKeys = helpLines();
        hud.helpPage = helpPage_;
    }
    if (session_.watching()) {
        const int k = kSpeeds[speed_];
        hud.items.insert(hud.items.begin(),
                         k == 0 ? std::string("watch max") : "watch " + std::to_string(k) + "x");
    }
    hud.flash = flash_;
    hud.tps = tps_;
    hud.paused = paused_;
    hud.help = help_;
    hud.confirmQuit = confirmQuit_;
    if (confirmQuit_) {
        hud.prompt = "Quit? Unsaved learning will be lost (" + quitReason_ + "). y/n";
    } else if (confirmReset_) {
        hud.prompt = "Forget everything learned? A backup is kept. y/n";
    }
    if (nextMatchAt_ && !blocked()) {
        hud.nextMatchIn = static_cast<int>(std::chrono::ceil<std::chrono::seconds>(
                                               std::max(Clock::duration{}, *nextMatchAt_ - now))
                                               .count());
    }
    ui::Renderer::PaneDrawer pane;
    if (paneOpen_) {
        pane = [this](ui::FrameBuffer& buf, const ui::Layout& layout) { drawPane(buf, layout); };
    }
    renderer_.render(frame_, session_.world(), hud, paneOpen_, pane);
    term_.present(frame_);
}

PlayResult Loop::run() {
    Clock::time_point next = now_() + tick_;
    if (std::optional<std::string> msg = session_.takeFlash()) {
        // What opening the save said: long enough to read (it may scroll if cut at the width).
        flash(std::move(*msg), now_());
        flashUntil_ = now_() + 4 * flashFor_;
    }
    bool wasRunning = false;
    lastKeyAt_ = now_();
    for (;;) {
        if (const int sig = signals_.terminateSignal(); sig != 0) {
            term_.restore();
            return {0, PlayResult::Reason::Signal, sig, ""};
        }
        if (signals_.takeStop()) {
            term_.suspend();
            signals_.stopProcess(); // returns after fg / SIGCONT
            term_.resume();
            paused_ = true;
        }
        if (signals_.takeContinue()) {
            term_.resume(); // someone else stopped and continued us: repaint, stay paused
            paused_ = true;
        }
        if (term_.inputClosed()) {
            term_.restore();
            return {0, PlayResult::Reason::InputClosed, 0, ""};
        }

        Clock::time_point now = now_();
        const core::World& world = session_.world();
        tooSmall_ =
            !ui::computeLayout(
                 term_.width(), term_.height(), world.arena.width(), world.arena.height(), false)
                 .fits;
        if (idlePause() && !blocked() && !world.matchOver && now - lastKeyAt_ >= *idlePause_) {
            paused_ = true; // nobody at the keyboard: do not play on alone
            flash("paused: no key for " +
                      std::to_string(static_cast<long long>(options_.idlePauseSeconds)) +
                      " s (p resumes)",
                  now);
            flashUntil_ = now + std::chrono::hours(24); // until a key
            idleFlash_ = true;
        }
        gate_.update(held() || world.matchOver, now);
        const bool running = !blocked() && !world.matchOver;
        if (running && !wasRunning) {
            next = now + tick_; // after a pause: no burst of catch-up ticks
        }
        wasRunning = running;
        if (speedChanged_) {
            next = now + tick_;
            speedChanged_ = false;
        }
        if (stepOnce_ && paused_ && !world.matchOver) {
            tickOnce(now); // watch mode, paused: o plays exactly one tick
        }
        stepOnce_ = false;
        if (running && now >= next) {
            tickOnce(now);
            next += tick_;
            if (next <= now) {
                next = now + tick_; // fell behind (slow machine, suspend): drop missed ticks
            }
        }
        if (session_.world().matchOver) {
            if (!nextMatchAt_) {
                nextMatchAt_ = now + nextMatchDelay_;
            }
            if (blocked()) {
                nextMatchAt_ = std::max(*nextMatchAt_, now + nextMatchDelay_);
            } else if (now >= *nextMatchAt_) {
                startNextMatch();
                wasRunning = false;
                continue;
            }
        }
        if (!flash_.empty() && now >= flashUntil_) {
            flash_.clear();
        }

        draw(now);

        // Sleep until the next thing that changes the screen: the tick deadline, the match
        // countdown's next second, the flash expiring; with none of them, until a key or signal.
        std::optional<Clock::time_point> wake;
        auto earliest = [&](Clock::time_point t) { wake = wake ? std::min(*wake, t) : t; };
        if (running) {
            earliest(next);
            if (idlePause()) {
                earliest(lastKeyAt_ + *idlePause_);
            }
        }
        if (nextMatchAt_ && !blocked()) {
            const auto left = *nextMatchAt_ - now;
            earliest(now + left % std::chrono::seconds(1) + milliseconds(1));
            earliest(*nextMatchAt_);
        }
        if (!flash_.empty()) {
            earliest(flashUntil_);
        }
        if (const auto t = gate_.nextChange(now)) {
            earliest(*t); // the countdown's next number, or its end
        }
        const int timeout = wake ? msUntil(*wake, now_()) : -1;
        if (term_.wait(timeout, signals_.waitMask()) == ui::WaitResult::Closed) {
            continue;
        }
        now = now_();
        for (int key = term_.readKey(); key != ui::kNoKey; key = term_.readKey()) {
            lastKeyAt_ = now;
            if (idleFlash_) {
                flash_.clear();
                idleFlash_ = false;
            }
            if (handleKey(key, now) == KeyResult::Quit) {
                term_.restore();
                return {0, PlayResult::Reason::Quit, 0, ""};
            }
        }
    }
}

} // namespace

StartGate::StartGate(Clock::duration countdown, bool awaitKey)
    : countdown_(std::max(Clock::duration::zero(), countdown)),
      awaitingKey_(awaitKey && countdown > Clock::duration::zero()) {}

void StartGate::keyPressed() {
    awaitingKey_ = false;
    wasHeld_ = true;
}

void StartGate::update(bool held, Clock::time_point now) {
    if (!enabled()) {
        return;
    }
    if (held || awaitingKey_) {
        wasHeld_ = true;
        end_.reset(); // a pause during the countdown: it counts down again from the top after
        return;
    }
    if (wasHeld_) {
        end_ = now + countdown_;
        wasHeld_ = false;
    }
    if (end_ && now >= *end_) {
        end_.reset();
    }
}

int StartGate::secondsLeft(Clock::time_point now) const {
    if (!end_) {
        return 0;
    }
    const auto left = std::chrono::ceil<std::chrono::seconds>(*end_ - now).count();
    return static_cast<int>(std::max<long long>(1, left));
}

std::optional<StartGate::Clock::time_point> StartGate::nextChange(Clock::time_point now) const {
    if (!end_) {
        return std::nullopt;
    }
    const Clock::duration left = *end_ - now;
    if (left <= Clock::duration::zero()) {
        return now;
    }
    const Clock::duration toNext = left % std::chrono::seconds(1);
    return toNext > Clock::duration::zero() ? now + toNext : now + std::chrono::seconds(1);
}

int GuardSignals::terminateSignal() const {
    return guard_.terminateSignal();
}
bool GuardSignals::takeStop() {
    return guard_.takeStop();
}
bool GuardSignals::takeContinue() {
    return guard_.takeContinue();
}
void GuardSignals::stopProcess() {
    guard_.stopProcess();
}
const sigset_t* GuardSignals::waitMask() const {
    return &guard_.waitMask();
}

PlayResult playOn(Session& session,
                  const PlayOptions& options,
                  ui::Screen& screen,
                  PlaySignals& signals,
                  PlayClock clock) {
    try {
        Loop loop(session, options, screen, signals, std::move(clock));
        return loop.run();
    } catch (const std::exception& e) {
        screen.restore();
        return {1, PlayResult::Reason::Error, 0, std::string("fatal error: ") + e.what()};
    } catch (...) {
        screen.restore();
        return {1, PlayResult::Reason::Error, 0, "fatal error"};
    }
}

PlayResult playInteractive(Session& session, const PlayOptions& options) {
    ui::SignalGuard guard; // before the terminal, so curses leaves INT/TERM/TSTP to us
    core::Result<std::unique_ptr<ui::Terminal>> term =
        ui::Terminal::open({options.color, options.ascii});
    if (!term) {
        return {1, PlayResult::Reason::NoTerminal, 0, term.message()};
    }
    GuardSignals signals(guard);
    return playOn(session, options, **term, signals);
}

int runInteractive(Session& session, const PlayOptions& options) {
    const PlayResult r = playInteractive(session, options);
    if (!r.message.empty()) {
        std::fprintf(stderr, "dodgeball: %s\n", r.message.c_str());
    }
    return r.exitCode;
}

} // namespace dodge::app
