/** One game as the interactive loop sees it: world, keyboard player, learning NPC, recorder. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/app/options.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/result.hpp"
#include "dodge/core/world.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dodge::agent {
class LearningNpc;
class BackgroundSolver;
class TickDriver;
} // namespace dodge::agent

namespace dodge::app {

class Recorder;
class SaveSession;
class SolveSchedule;
class Tracer;

/** One line of the help overlay: the keys and what they do. */
struct KeyHelp {
    std::string keys;
    std::string what;
};

/** The online re-solve's state, for the status line and the debug pane. */
struct OnlineStatus {
    double divergence = 0;        ///< D: visit-weighted KL of the model now vs the last solve
    double threshold = 0;         ///< a re-solve starts when D reaches it
    bool solving = false;         ///< a background solve is running
    std::int64_t policyTick = -1; ///< tick of the model the current policy was solved on
    std::int64_t solves = 0;      ///< policies computed so far
    double lastSolveMs = 0;       ///< wall-clock of the last solve
};

/**
 * The game the terminal front end plays: it owns the world, the keyboard controller that drives
 * the player, and the NPC (a learning agent). The UI feeds keys into keyboard() or handleKey(),
 * calls tick() at the fixed rate, and draws world() plus statusItems(). Nothing here does I/O
 * except the optional recorder.
 */
class Session {
public:
    /** The run settings (mode, trainTicks, tps, background, klThreshold, minSolveInterval:
     *  app::kRunSettings, their defaults included) and the two configs. */
    struct Options : RunOptions {
        core::GameConfig game;
        agent::AgentConfig agent;
    };

    explicit Session(Options options);
    Session(Options options, std::unique_ptr<agent::LearningNpc> npc);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    const core::World& world() const { return world_; }
    control::KeyboardController& keyboard() { return keyboard_; }

    /** Watch mode: `player` (a demonstrator or a cmd: bot) plays the player's side instead of
     *  the keyboard; the NPC learns from it as from a human. */
    void setPlayer(std::unique_ptr<control::Controller> player);
    /** A demonstrator or cmd: bot drives the NPC; the learner still watches both sides. */
    void setNpcDriver(std::unique_ptr<control::Controller> npc);
    /** True when a bot plays the player's side (the keyboard does not move it). */
    bool watching() const { return watching_; }
    /** The error that stopped a bot (its side then stands still), or "" while all is well. */
    const std::string& botError() const { return botError_; }

    /** One tick: the keyboard drives the player, the NPC decides, the learner observes. */
    core::TickEvents tick();
    /** After a match ended: reset positions and scores, keep what was learned. */
    void startNextMatch();
    /** Block until the background solver has no solve requested or running (tests that need a
     *  solve to have finished, whatever the machine's load); nothing without one. */
    void waitForSolver();

    /** Short name of what drives the NPC now, e.g. "fsm (training)" or "mdp". */
    std::string modeName() const;
    /** Extra status-line items from the NPC's learner, e.g. "obs 1234", "policy 12s". */
    std::vector<std::string> statusItems() const;
    /**
     * Keys the session handles beyond movement, throw, pause, help and quit (mode switching,
     * computing the policy...). Returns a message to flash on the status line when the key was
     * consumed, std::nullopt when it is not the session's key.
     */
    std::optional<std::string> handleKey(int key);
    /** X, once confirmed: keep the learning in a named pre-reset backup (with a save), then
     *  clear it; refuses (and says why) when the backup cannot be written. The message. */
    std::string resetLearning();
    /** Write the save now (q after a failed save): ok, or why not. */
    core::Status retrySave();
    /** Help overlay lines for the keys handleKey() takes (and X, which the loop confirms). */
    std::vector<KeyHelp> keyHelp() const;
    /** True when quitting now would lose learning: there is no save to write on the way out, or
     *  the last save attempt failed; and something was learned since the last save. */
    bool unsavedLearning() const;
    /** Mark the learning as saved (the save module calls this after writing). */
    void markSaved() { unsavedTicks_ = 0; }
    /** A one-off message for the status line (e.g. "policy computed"), taken once. */
    std::optional<std::string> takeFlash();
    /** Compute the NPC's policy now. */
    void solve();
    const Options& options() const { return options_; }
    /**
     * The learning curve: for each block of 100 balls the player threw (in the order their
     * flights ended), how many hit the NPC; the last entry is the block in progress, with
     * `curveBlockFill()` balls so far.
     */
    const std::vector<int>& hitsPer100Balls() const { return curve_; }
    int curveBlockFill() const { return curveFill_; }
    OnlineStatus onlineStatus() const;

    /** Record every tick's commands to a script (see control/script.hpp). */
    void setRecorder(Recorder* recorder) { recorder_ = recorder; }
    /** Replay (replay.hpp): the background solves follow `schedule` (submitted and installed at
     *  the recorded ticks, solved synchronously) instead of the divergence and the clock. */
    void setSolveSchedule(SolveSchedule* schedule) { schedule_ = schedule; }
    /** Write one trace line per tick (see trace.hpp). */
    void setTracer(Tracer* tracer) { tracer_ = tracer; }
    /** Autosave through `saves` (checked every tick, written on a background thread); a failed
     *  write is flashed on the status line. Quitting then loses nothing: the caller saves. */
    void setSaves(SaveSession* saves) { saves_ = saves; }
    /** Show a message on the status line (e.g. what loading the save said). */
    void flash(std::string message) { flash_ = std::move(message); }
    agent::LearningNpc* npc() { return npc_.get(); }
    const agent::LearningNpc* npc() const { return npc_.get(); }

private:
    Options options_;
    core::World world_;
    control::KeyboardController keyboard_;
    std::unique_ptr<control::Controller> player_;    ///< watch mode: a bot instead of the keys
    std::unique_ptr<control::Controller> npcDriver_; ///< a bot driving the NPC
    bool watching_ = false;
    bool hasNpcDriver_ = false;
    std::string botError_;
    core::Command botDecide(std::unique_ptr<control::Controller>& bot, int side);
    /** One side as the tick driver sees it: the keyboard, the learner or a bot (a bot's failure
     *  is caught: its side then stands still). */
    class Side final : public control::Controller {
    public:
        Side(Session& session, int side) : session_(session), side_(side) {}
        core::Command decide(const core::World& world, int self) override;
        std::string_view name() const override { return "session-side"; }
        void reset() override;

    private:
        Session& session_;
        int side_;
    };
    Side playerSide_{*this, core::kPlayer};
    Side npcSide_{*this, core::kNpc};
    std::unique_ptr<agent::LearningNpc> npc_;
    Recorder* recorder_ = nullptr;
    Tracer* tracer_ = nullptr;
    SaveSession* saves_ = nullptr;
    SolveSchedule* schedule_ = nullptr;
    std::unique_ptr<agent::TickDriver> driver_; ///< the tick protocol (agent/tick_driver.hpp)
    void online();
    void installSolve();
    /** A replay event (`#% TICK what`) for the recording, if any. */
    void note(std::string_view what);

    std::unique_ptr<agent::BackgroundSolver> solver_;
    double divergence_ = 0;
    std::int64_t lastSubmitTick_ = 0;
    std::int64_t syncSolves_ = 0;
    std::int64_t lastSolveTick_ = 0;
    std::int64_t unsavedTicks_ = 0;
    std::optional<std::string> flash_;
    std::vector<int> curve_{0};
    int curveFill_ = 0;
};

/** The interactive game's session options from the command line (with or without a save). */
Session::Options playSessionOptions(const GameOptions& options);

} // namespace dodge::app
