/**
 * `dodgeball replay FILE`: re-runs an interactive recording deterministically, learner included.
 *
 * A replayable recording (version 2) is a script (docs/SCRIPTS.md) whose `#%` comment lines say
 * what shaped the learner besides the commands; the script parser skips them, so
 * `--headless --script FILE` still replays its commands as before. The lines, in the order they
 * happened (TICK is the world's tick when it happened, between ticks):
 *
 *     #% replay 2
 *     #% session mode=mdp train=600 tps=10 background=1 kl=0.02 interval=20 npc=learner
 *     #% start FILE.start.dbsave fnv1a64=0123456789abcdef save=saves/default.dbsave
 *     #% TICK mode NAME | solve | mistakes X | reset | restart | submit | install REQUEST
 *
 * `start` names the learner as the session began (a save written next to the recording, with
 * the hash of its bytes; `save=` is the save it was loaded from, for information). `submit` is a
 * background solve accepted at the end of tick TICK; `install REQUEST` installs the solve
 * submitted at tick REQUEST before the tick after TICK. A replay solves each one synchronously
 * when submitted and installs it at the recorded tick, so wall-clock never shows.
 * Recordings without `#% replay` (version 1: commands only) are refused with a pointer to the
 * headless replay.
 */
#pragma once

#include "dodge/agent/background_solver.hpp"
#include "dodge/app/play.hpp"
#include "dodge/app/session.hpp"
#include "dodge/control/script.hpp"

#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace dodge::control {
class ScriptController;
}

namespace dodge::app {

class Recorder;

/** The version of the `#%` lines this build writes and reads. */
inline constexpr int kReplayVersion = 2;

/** A recording that cannot be replayed, or a replay that no longer matches it. */
class ReplayError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/**
 * Start a replayable recording: writes the learner as it is now to RECORD.start.dbsave and the
 * header lines to `recorder`. `npcIsLearner`: no bot drives the NPC (--npc). `savePath` is the
 * save the session loaded ("" for none). Call after
 * Recorder::open and before the first tick. Ok, or why it failed.
 */
core::Status beginReplayRecording(Recorder& recorder,
                                  const std::string& recordPath,
                                  const Session& session,
                                  bool npcIsLearner,
                                  const std::string& savePath);

/** One event of a recording. */
struct ReplayEvent {
    enum class Kind { Mode, Solve, Mistakes, Reset, Restart, Submit, Install };
    std::int64_t tick = 0;
    Kind kind = Kind::Solve;
    agent::Mode mode = agent::Mode::Mdp; ///< Mode
    double mistakes = 0;                 ///< Mistakes
    std::int64_t request = 0;            ///< Install: the submit tick of the installed solve
};

/** A loaded recording: the commands, the session's settings, the start save, the events. */
struct Recording {
    std::string path;
    std::shared_ptr<const control::Script> script;
    Session::Options options;
    bool npcIsLearner = true; ///< else a bot drove the NPC: its recorded commands are replayed
    std::string startPath;    ///< the start save read
    std::string startBytes;   ///< its bytes (checked against startHash)
    std::uint64_t startHash = 0;
    std::string fromSave; ///< the save the session had loaded, for information
    std::vector<ReplayEvent> events;
    /** Ticks recorded. */
    std::int64_t ticks() const { return script->tickCount(); }
};

/** FNV-1a, 64 bits, of `bytes` (the start save's hash). */
std::uint64_t fnv1a64(std::string_view bytes);

/**
 * Read a recording. `startSave` replaces the start save the recording names (its hash must
 * match). Throws ReplayError with a complete message ("FILE: ...") on any problem.
 */
Recording loadRecording(const std::string& path, const std::string& startSave = {});

/** The background solves as recorded, for Session::setSolveSchedule. */
class SolveSchedule {
public:
    explicit SolveSchedule(const std::vector<ReplayEvent>& events);
    bool submitAt(std::int64_t tick) const { return submits_.count(tick) > 0; }
    std::optional<std::int64_t> installAt(std::int64_t tick) const;
    /** A solve submitted at `request`, finished, until installed. */
    void hold(std::int64_t request, agent::BackgroundSolver::Result result);
    /** The held solve of `request`; throws ReplayError when there is none. */
    agent::BackgroundSolver::Result takeHeld(std::int64_t request);

private:
    std::set<std::int64_t> submits_;
    std::map<std::int64_t, std::int64_t> installs_; ///< tick -> request
    std::map<std::int64_t, agent::BackgroundSolver::Result> held_;
};

/**
 * A recording re-run from its start: the recorded player's commands, the learner (or the
 * recorded NPC bot's commands), the key events and match restarts at their ticks, the background
 * solves at theirs. Every tick the learner's NPC command is checked against the recorded one.
 */
class Replay {
public:
    explicit Replay(const Recording& recording);
    ~Replay();
    Replay(const Replay&) = delete;
    Replay& operator=(const Replay&) = delete;

    /** Play one recorded tick (with the events before it); false when the recording is over
     *  (its last events applied). Throws ReplayError when the replay departs from it. */
    bool step();
    /** Ticks played so far. */
    std::int64_t played() const { return played_; }
    bool finished() const { return played_ >= recording_.ticks(); }
    Session& session() { return *session_; }
    const Session& session() const { return *session_; }
    const Recording& recording() const { return recording_; }

private:
    class CheckedNpc;
    void applyEvents();
    const Recording& recording_;
    SolveSchedule schedule_;
    std::unique_ptr<Session> session_;
    CheckedNpc* checker_ = nullptr; ///< owned by the session (its NPC driver)
    std::size_t next_ = 0;          ///< next key event in recording_.events
    std::int64_t played_ = 0;
    bool tail_ = false; ///< the events after the last tick are applied
};

/** Options of `dodgeball replay`. */
struct ReplayOptions {
    std::string file;
    std::string save;  ///< --save: the start save, instead of the one the recording names
    std::string trace; ///< --trace FILE (with --headless)
    bool headless = false;
    std::optional<std::int64_t> seek; ///< --seek TICK: start there (the terminal form)
    bool ascii = false;
    std::string color = "auto";
};

/**
 * `dodgeball replay --headless FILE`: re-runs it and prints a JSON summary (ticks, score, the
 * policy hash, the solves installed). 0; 2 for a recording that cannot be read (or a start save
 * whose hash differs); 1 when the replay departs from the recording or writing fails.
 */
int runReplayHeadless(const ReplayOptions& options, std::ostream& out, std::ostream& err);

/** `dodgeball replay FILE` in the terminal (replay_view.cpp). Exit code as above. */
int runReplayInteractive(const ReplayOptions& options);

/**
 * The loop of runReplayInteractive() on any screen (a test's fake one): `recording` re-run from
 * the start (or `seek`), with the time from `clock` (empty = steady_clock::now). 0 on q, a signal
 * or a closed input. Throws ReplayError when the replay departs from the recording. The screen
 * is left as it is: the caller restores it.
 */
int replayOn(const Recording& recording,
             std::optional<std::int64_t> seek,
             ui::Screen& screen,
             PlaySignals& signals,
             PlayClock clock = {});

} // namespace dodge::app
