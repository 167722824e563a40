/**
 * Test helper: a ui::Screen without a terminal, for driving the interactive loop (app::playOn).
 * It feeds keys, resizes and a closing input from a script of fake times, keeps its own clock
 * (the loop's PlayClock is `[&] { return screen.now(); }`), and records the text of every frame
 * presented. Time passes only inside wait(): it jumps to the next scripted event or the end of the
 * timeout, whichever comes first, so minutes of play run in milliseconds and never sleep.
 */
#pragma once

#include "dodge/app/play.hpp"
#include "dodge/ui/key_map.hpp"
#include "dodge/ui/screen.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace dodge::test {

class FakeScreen final : public ui::Screen {
public:
    using Clock = std::chrono::steady_clock;

    /** One presented frame: when (since the screen was made), its rows as text, and what the
     *  test's probe said then (e.g. the world's tick). */
    struct Frame {
        Clock::duration at{};
        int width = 0;
        int height = 0;
        std::vector<std::string> rows;
        std::int64_t probe = 0;
        bool contains(std::string_view s) const {
            return std::any_of(rows.begin(), rows.end(), [&](const std::string& r) {
                return r.find(s) != std::string::npos;
            });
        }
        std::string text() const {
            std::string t;
            for (const std::string& r : rows) {
                t += r;
                t.push_back('\n');
            }
            return t;
        }
    };

    explicit FakeScreen(int width = 80, int height = 24) : width_(width), height_(height) {}

    // --- The script: events at fake times since the screen was made. -------------------------
    void keyAt(Clock::duration at, int key) { add({at, Event::Key, key, 0, 0}); }
    /** Every character of `keys`, in order, at the same time (one wake reads them all). */
    void keysAt(Clock::duration at, std::string_view keys) {
        for (const char c : keys) {
            keyAt(at, static_cast<unsigned char>(c));
        }
    }
    /** The size changes, then key::kResize arrives (as curses delivers KEY_RESIZE). */
    void resizeAt(Clock::duration at, int width, int height) {
        add({at, Event::Resize, ui::key::kResize, width, height});
    }
    /** The input hangs up (a closed pty): wait() says Closed from then on. */
    void closeAt(Clock::duration at) { add({at, Event::Close, 0, 0, 0}); }
    /** A signal arrives: wait() says Interrupted, and FakeSignals reports it. */
    void signalAt(Clock::duration at, int sig) { add({at, Event::Signal, sig, 0, 0}); }
    /** The signals that arrived and were not taken yet (FakeSignals takes them). */
    std::vector<int>& raised() { return raised_; }
    const std::vector<int>& raised() const { return raised_; }
    /** Called at each present; its value is stored in Frame::probe. */
    void setProbe(std::function<std::int64_t()> probe) { probe_ = std::move(probe); }

    // --- What happened. ----------------------------------------------------------------------
    Clock::time_point now() const { return now_; }
    Clock::duration elapsed() const { return now_ - start_; }
    Clock::time_point at(Clock::duration since) const { return start_ + since; }
    const std::vector<Frame>& frames() const { return frames_; }
    /** The last frame presented at or before `t` since start (nullptr when none). */
    const Frame* frameAt(Clock::duration t) const {
        const Frame* found = nullptr;
        for (const Frame& f : frames_) {
            if (f.at > t) {
                break;
            }
            found = &f;
        }
        return found;
    }
    bool restored() const { return restored_; }
    int suspends() const { return suspends_; }
    int resumes() const { return resumes_; }
    /** wait() found nothing scripted and no timeout: a real terminal would block for ever. */
    bool blockedForever() const { return blockedForever_; }
    /** wait() was asked, spinLimit times in a row, to wait 0 ms with nothing to read: the loop
     *  was busy-waiting (a real terminal would burn a CPU). The input was then closed. */
    bool spun() const { return spun_; }
    /** Fake time passed timeLimit: the loop did not end when the script did. The input was then
     *  closed. */
    bool ranOut() const { return ranOut_; }
    void setSpinLimit(int n) { spinLimit_ = n; }
    void setTimeLimit(Clock::duration limit) { timeLimit_ = limit; }
    /** The timeouts wait() was asked for, in order (-1 = none). */
    const std::vector<int>& timeouts() const { return timeouts_; }

    // --- ui::Screen. -------------------------------------------------------------------------
    int width() const override { return width_; }
    int height() const override { return height_; }
    bool unicode() const override { return false; }
    bool color() const override { return false; }

    void present(const ui::FrameBuffer& frame) override {
        Frame f;
        f.at = elapsed();
        f.width = frame.width();
        f.height = frame.height();
        f.rows = frame.toText();
        f.probe = probe_ ? probe_() : 0;
        frames_.push_back(std::move(f));
    }

    ui::WaitResult wait(int timeoutMs, const sigset_t*) override {
        timeouts_.push_back(timeoutMs);
        if (closed_) {
            return ui::WaitResult::Closed;
        }
        if (!pending_.empty()) {
            return ui::WaitResult::Input;
        }
        if (elapsed() >= timeLimit_) {
            ranOut_ = true;
            closed_ = true;
            return ui::WaitResult::Closed;
        }
        const bool timed = timeoutMs >= 0;
        const Clock::time_point deadline = now_ + std::chrono::milliseconds(timed ? timeoutMs : 0);
        if (next_ < script_.size() && (!timed || at(script_[next_].at) <= deadline)) {
            zeroWaits_ = 0;
            now_ = std::max(now_, at(script_[next_].at));
            bool interrupted = false;
            while (next_ < script_.size() && at(script_[next_].at) <= now_) {
                interrupted = script_[next_].kind == Event::Signal || interrupted;
                apply(script_[next_++]);
            }
            return closed_       ? ui::WaitResult::Closed
                   : interrupted ? ui::WaitResult::Interrupted
                                 : ui::WaitResult::Input;
        }
        if (!timed) {
            // Nothing will ever come: end the game as a hung-up terminal would, and say so.
            blockedForever_ = true;
            closed_ = true;
            return ui::WaitResult::Closed;
        }
        zeroWaits_ = timeoutMs == 0 ? zeroWaits_ + 1 : 0;
        if (zeroWaits_ >= spinLimit_) {
            spun_ = true;
            closed_ = true;
            return ui::WaitResult::Closed;
        }
        now_ = deadline;
        return ui::WaitResult::Timeout;
    }

    int readKey() override {
        if (pending_.empty()) {
            return ui::kNoKey;
        }
        const int k = pending_.front();
        pending_.pop_front();
        return k;
    }
    bool inputClosed() const override { return closed_; }
    void restore() override { restored_ = true; }
    void suspend() override { ++suspends_; }
    void resume() override { ++resumes_; }

private:
    struct Event {
        Clock::duration at;
        enum Kind { Key, Resize, Close, Signal } kind;
        int key;
        int width;
        int height;
    };

    void add(Event e) {
        // Kept in time order; events at the same time stay in the order they were added.
        const auto pos =
            std::upper_bound(script_.begin() + static_cast<std::ptrdiff_t>(next_),
                             script_.end(),
                             e.at,
                             [](Clock::duration t, const Event& x) { return t < x.at; });
        script_.insert(pos, e);
    }

    void apply(const Event& e) {
        switch (e.kind) {
        case Event::Key:
            pending_.push_back(e.key);
            break;
        case Event::Resize:
            width_ = e.width;
            height_ = e.height;
            pending_.push_back(e.key);
            break;
        case Event::Close:
            closed_ = true;
            break;
        case Event::Signal:
            raised_.push_back(e.key);
            break;
        }
    }

    int width_;
    int height_;
    const Clock::time_point start_ = Clock::time_point{} + std::chrono::hours(1);
    Clock::time_point now_ = start_;
    std::vector<Event> script_;
    std::size_t next_ = 0;
    std::deque<int> pending_;
    std::vector<Frame> frames_;
    std::function<std::int64_t()> probe_;
    std::vector<int> timeouts_;
    std::vector<int> raised_;
    bool closed_ = false;
    bool restored_ = false;
    bool blockedForever_ = false;
    bool spun_ = false;
    bool ranOut_ = false;
    int zeroWaits_ = 0;
    int spinLimit_ = 10000;
    Clock::duration timeLimit_ = std::chrono::minutes(30);
    int suspends_ = 0;
    int resumes_ = 0;
};

/** The signals of a FakeScreen's script, as app::playOn asks for them. */
class FakeSignals final : public app::PlaySignals {
public:
    explicit FakeSignals(FakeScreen& screen) : screen_(screen) {}
    int stopped = 0; ///< how often stopProcess() ran

    int terminateSignal() const override {
        for (const int s : screen_.raised()) {
            if (s == SIGINT || s == SIGTERM || s == SIGHUP) {
                return s;
            }
        }
        return 0;
    }
    bool takeStop() override { return take(SIGTSTP); }
    bool takeContinue() override { return take(SIGCONT); }
    void stopProcess() override { ++stopped; }
    const sigset_t* waitMask() const override { return nullptr; }

private:
    bool take(int sig) {
        std::vector<int>& r = screen_.raised();
        const auto it = std::find(r.begin(), r.end(), sig);
        if (it == r.end()) {
            return false;
        }
        r.erase(it);
        return true;
    }
    FakeScreen& screen_;
};

} // namespace dodge::test
