// `dodgeball replay FILE` in the terminal: the recorded game again, with pause, step, speed,
// seek and the debug pane. The session's keys (modes, c, X, +/-) are not live: they would make
// another game.
#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/pane_keys.hpp"
#include "dodge/app/replay.hpp"
#include "dodge/ui/debug_pane.hpp"
#include "dodge/ui/frame_buffer.hpp"
#include "dodge/ui/key_map.hpp"
#include "dodge/ui/key_table.hpp"
#include "dodge/ui/layout.hpp"
#include "dodge/ui/renderer.hpp"
#include "dodge/ui/signals.hpp"
#include "dodge/ui/terminal.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <iostream>

namespace dodge::app {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxFrameSide = 4096;
/** Speeds: multiples of the recorded --tps, 0 = as fast as the terminal draws (watch mode's). */
constexpr std::array<int, 6> kSpeeds{1, 2, 4, 8, 16, 0};

class ReplayLoop {
public:
    ReplayLoop(const Recording& rec, ui::Screen& term, PlaySignals& signals, PlayClock clock)
        : rec_(rec), term_(term), signals_(signals),
          now_(clock ? std::move(clock) : PlayClock([] { return Clock::now(); })),
          renderer_(term.unicode() ? ui::Glyphs::makeUnicode() : ui::Glyphs::makeAscii()),
          pane_(term.unicode(), term.color()),
          tps_(std::isfinite(rec.options.tps) && rec.options.tps > 0
                   ? std::clamp(rec.options.tps, 0.01, 1000.0)
                   : 10.0) {
        replay_ = std::make_unique<Replay>(rec_);
    }

    /** Re-simulate from the start (or on from here) to `tick`, paused there. */
    void seek(std::int64_t tick, Clock::time_point now) {
        tick = std::clamp<std::int64_t>(tick, 0, rec_.ticks());
        const auto t0 = Clock::now(); // the seek's own wall-clock cost, for display only
        if (tick < replay_->played()) {
            replay_ = std::make_unique<Replay>(rec_);
        }
        while (replay_->played() < tick && replay_->step()) {
        }
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        paused_ = true;
        flash(fmt::format("at tick {} (seek took {:.0f} ms)", replay_->played(), ms), now);
    }

    /** 0 on q, a signal or a closed input. Throws ReplayError when the replay departs. */
    int run();
    Clock::time_point now() const { return now_(); }

private:
    void flash(std::string text, Clock::time_point now) {
        flash_ = std::move(text);
        flashUntil_ = now + std::chrono::seconds(3);
    }
    void tickOnce(Clock::time_point now) {
        if (!replay_->step()) {
            paused_ = true;
            flash(fmt::format("end of the recording at tick {}: [ or g seeks, q quits",
                              replay_->played()),
                  now);
            flashUntil_ = now + std::chrono::hours(24);
        }
    }
    bool handleKey(int key, Clock::time_point now); // false: quit
    bool handlePaneKey(int key, Clock::time_point now);
    void draw();
    Clock::duration tickLength() const {
        const int k = kSpeeds[speed_];
        return k == 0 ? Clock::duration::zero()
                      : std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(1.0 / (tps_ * k)));
    }

    const Recording& rec_;
    ui::Screen& term_;
    PlaySignals& signals_;
    PlayClock now_;
    ui::Renderer renderer_;
    ui::DebugPane pane_;
    agent::DebugView view_;
    ui::FrameBuffer frame_;
    std::unique_ptr<Replay> replay_;
    double tps_;
    std::size_t speed_ = 0;
    bool paused_ = false;
    bool help_ = false;
    bool paneOpen_ = false;
    bool stepOnce_ = false;
    bool retime_ = false;
    std::optional<std::string> seekInput_; ///< the tick being typed after g
    std::string flash_;
    Clock::time_point flashUntil_{};
};

bool ReplayLoop::handlePaneKey(int key, Clock::time_point now) {
    using ui::PaneCommand;
    const agent::LearningNpc& npc = *replay_->session().npc();
    const core::World& world = replay_->session().world();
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
        break;
    case PaneCommand::Step:
    case PaneCommand::Sweep:
    case PaneCommand::Converge:
    case PaneCommand::ResetValues:
        flash("value-iteration step mode is the game's (it would change nothing here)", now);
        break;
    default: // the view commands, applied above
        break;
    }
    return true;
}

bool ReplayLoop::handleKey(int key, Clock::time_point now) {
    const ui::KeyAction a = ui::mapKey(key);
    if (a.action == ui::Action::Resize) {
        return true;
    }
    if (seekInput_) {
        if (key >= '0' && key <= '9' && seekInput_->size() < 12) {
            seekInput_->push_back(static_cast<char>(key));
        } else if (a.action == ui::Action::Enter) {
            const std::string digits = *seekInput_;
            seekInput_.reset();
            if (!digits.empty()) {
                seek(std::stoll(digits), now);
            }
        } else {
            seekInput_.reset(); // ESC or any other key cancels
            flash("no seek", now);
        }
        return true;
    }
    if (a.action == ui::Action::Other && handlePaneKey(key, now)) {
        return true;
    }
    switch (a.action) {
    case ui::Action::Quit:
        return false;
    case ui::Action::Help:
        help_ = !help_;
        return true;
    case ui::Action::Pause:
        if (help_) {
            help_ = false;
        } else {
            paused_ = !paused_;
            retime_ = true;
        }
        return true;
    default:
        break;
    }
    switch (ui::replayCommand(key)) {
    case ui::ReplayCommand::Seek:
        seekInput_ = std::string();
        return true;
    case ui::ReplayCommand::Back:
        seek(replay_->played() - 100, now);
        return true;
    case ui::ReplayCommand::Forward:
        seek(replay_->played() + 100, now);
        return true;
    case ui::ReplayCommand::None:
        break;
    }
    switch (ui::watchCommand(key)) {
    case ui::WatchCommand::Faster:
    case ui::WatchCommand::Slower:
        if (ui::watchCommand(key) == ui::WatchCommand::Faster && speed_ + 1 < kSpeeds.size()) {
            ++speed_;
        } else if (ui::watchCommand(key) == ui::WatchCommand::Slower && speed_ > 0) {
            --speed_;
        }
        retime_ = true;
        flash(kSpeeds[speed_] == 0 ? std::string("replay speed: as fast as the terminal draws")
                                   : fmt::format("replay speed: {}x", kSpeeds[speed_]),
              now);
        return true;
    case ui::WatchCommand::Step:
        stepWhilePaused(paused_, stepOnce_, [&](std::string m) { flash(std::move(m), now); });
        return true;
    case ui::WatchCommand::None:
        break;
    }
    if (ui::sessionCommand(key) != ui::SessionCommand::None) {
        flash("a replay plays the game as recorded: the session's keys are off", now);
    }
    return true;
}

void ReplayLoop::draw() {
    const int w = std::clamp(term_.width(), 0, kMaxFrameSide);
    const int h = std::clamp(term_.height(), 0, kMaxFrameSide);
    if (frame_.width() != w || frame_.height() != h) {
        frame_.reset(w, h);
    }
    Session& session = replay_->session();
    ui::Hud hud;
    hud.mode = session.modeName();
    const int k = kSpeeds[speed_];
    hud.items.push_back(fmt::format("replay {}/{} {}",
                                    replay_->played(),
                                    rec_.ticks(),
                                    k == 0 ? std::string("max") : fmt::format("{}x", k)));
    for (std::string& item : session.statusItems()) {
        hud.items.push_back(std::move(item));
    }
    hud.gameKeys = false; // the replay's keys are not the game's
    if (help_) {
        hud.sessionKeys = ui::replayKeyHelp();
    }
    hud.flash = flash_;
    if (seekInput_) {
        hud.prompt = fmt::format(
            "seek to tick (0..{}): {}_  Enter seeks, ESC cancels", rec_.ticks(), *seekInput_);
    }
    hud.tps = tps_;
    hud.paused = paused_;
    hud.help = help_;
    ui::Renderer::PaneDrawer drawer;
    if (paneOpen_) {
        drawer = [this, &session](ui::FrameBuffer& buf, const ui::Layout& layout) {
            ui::Rect r = layout.pane;
            if (r.empty()) {
                const int pw =
                    std::min(buf.width(), std::max(ui::kPaneMinWidth + 2, buf.width() / 2));
                r = {buf.width() - pw, ui::kStatusRows, pw, buf.height() - ui::kStatusRows};
                buf.fill(r, U' ');
            }
            const ui::PaneExtras extras = paneExtras(session, PaneOwner::Replay);
            pane_.draw(buf, r, view_.snapshot(*session.npc(), session.world()), extras);
        };
    }
    renderer_.render(frame_, session.world(), hud, paneOpen_, drawer);
    term_.present(frame_);
}

int ReplayLoop::run() {
    Clock::time_point next = now_() + tickLength();
    for (;;) {
        if (signals_.terminateSignal() != 0 || term_.inputClosed()) {
            return 0;
        }
        if (signals_.takeStop()) {
            term_.suspend();
            signals_.stopProcess();
            term_.resume();
            paused_ = true;
        }
        if (signals_.takeContinue()) {
            term_.resume();
            paused_ = true;
        }
        Clock::time_point now = now_();
        if (!paused_ && !help_ && !seekInput_ && replay_->finished()) {
            tickOnce(now); // resumed at the end (after a seek there): pause and say so
        }
        const bool running = !paused_ && !help_ && !seekInput_ && !replay_->finished();
        if (retime_) {
            next = now + tickLength();
            retime_ = false;
        }
        if (stepOnce_) {
            stepOnce_ = false;
            tickOnce(now);
        }
        if (running && now >= next) {
            tickOnce(now);
            next += tickLength();
            if (next <= now) {
                next = now + tickLength();
            }
        }
        if (!flash_.empty() && now >= flashUntil_) {
            flash_.clear();
        }
        draw();
        int timeout = -1;
        if (running) {
            timeout = static_cast<int>(std::max<long long>(
                0, std::chrono::ceil<std::chrono::milliseconds>(next - now_()).count()));
        } else if (!flash_.empty()) {
            timeout = static_cast<int>(std::clamp<long long>(
                std::chrono::ceil<std::chrono::milliseconds>(flashUntil_ - now_()).count(),
                0,
                24LL * 3600 * 1000));
        }
        if (term_.wait(timeout, signals_.waitMask()) == ui::WaitResult::Closed) {
            continue;
        }
        now = now_();
        for (int key = term_.readKey(); key != ui::kNoKey; key = term_.readKey()) {
            if (!handleKey(key, now)) {
                return 0;
            }
        }
    }
}

} // namespace

int runReplayInteractive(const ReplayOptions& o) {
    std::optional<Recording> rec;
    try {
        rec.emplace(loadRecording(o.file, o.save));
    } catch (const ReplayError& e) {
        std::cerr << "dodgeball: " << e.what() << "\n";
        return 2;
    }
    if (const std::string why = ui::Terminal::checkUsable(); !why.empty()) {
        std::cerr << "dodgeball: replay: " << why << "\n";
        return 1;
    }
    ui::SignalGuard signals;
    const ui::ColorMode color = o.color == "always"  ? ui::ColorMode::Always
                                : o.color == "never" ? ui::ColorMode::Never
                                                     : ui::ColorMode::Auto;
    core::Result<std::unique_ptr<ui::Terminal>> opened = ui::Terminal::open({color, o.ascii});
    if (!opened) {
        std::cerr << "dodgeball: " << opened.message() << "\n";
        return 1;
    }
    const std::unique_ptr<ui::Terminal> term = std::move(opened).value();
    GuardSignals playSignals(signals);
    try {
        const int code = replayOn(*rec, o.seek, *term, playSignals);
        term->restore();
        return code;
    } catch (const std::exception& e) {
        term->restore();
        std::cerr << "dodgeball: " << e.what() << "\n";
        return 1;
    }
}

int replayOn(const Recording& recording,
             std::optional<std::int64_t> seek,
             ui::Screen& screen,
             PlaySignals& signals,
             PlayClock clock) {
    ReplayLoop loop(recording, screen, signals, std::move(clock));
    if (seek) {
        loop.seek(*seek, loop.now());
    }
    return loop.run();
}

} // namespace dodge::app
