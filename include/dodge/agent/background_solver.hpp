/** Re-solving the NPC's policy on a worker thread while the game goes on. */
#pragma once

#include "dodge/agent/learning_npc.hpp"

#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace dodge::agent {

/**
 * The worker owns its own copy of each level's experience and brings it up to date from the
 * journal the levels write (JournalEntry, the same entries the levels apply to their own counts),
 * so the game thread never copies a model: it appends O(1) entries per observation and hands the
 * journal over by swapping two vectors under a mutex. A solve uses the fast exact solver (Jacobi,
 * warm-started from the previous V, span stopping rule: the same greedy policy as the paper's
 * Jacobi run up to near-ties); the result is installed by the game thread between ticks
 * (install()), so a tick never waits. Headless and experiment runs solve synchronously instead:
 * wall-clock must not decide results.
 */
class BackgroundSolver {
public:
    /** The worker thread's niceness (Linux): below the game thread, which keeps its own. */
    static constexpr int kWorkerNice = 10;
    /** Starts the worker with a copy of the npc's current experience and journals its levels. */
    explicit BackgroundSolver(LearningNpc& npc);
    ~BackgroundSolver();
    BackgroundSolver(const BackgroundSolver&) = delete;
    BackgroundSolver& operator=(const BackgroundSolver&) = delete;

    /** Game thread: pass the journal on; with `solve`, also start a solve (if none running).
     *  Returns false when a solve was asked for while one is still running. */
    bool submit(bool solve, std::int64_t tick);
    /** Game thread: install a finished solve into the npc; returns true when one was installed. */
    bool install();
    /** One finished solve: a policy per level (the zone level first). */
    using Result = std::array<std::optional<SolvedPolicy>, 2>;
    /** Game thread: the finished solve, taken out (not installed); nullopt when none is ready.
     *  install() is take() then install(result). Replays hold results this way. */
    std::optional<Result> take();
    /** Game thread: install a result take() gave. */
    void install(Result result);
    /** Block until no solve is requested or running (replays solve synchronously). */
    void waitIdle();
    bool solving() const;
    std::int64_t solves() const { return solves_; }
    /** Level solves whose model was updated row by row (not rebuilt from the counts). */
    std::int64_t incrementalModels() const { return incrementalModels_.load(); }
    double lastSolveMs() const { return lastSolveMs_; }

private:
    struct Level {
        learning::LevelCounts counts;      ///< the game level's, brought up to date by the journal
        const LevelShape* shape = nullptr; ///< the level's (immutable, shared read-only)
        Eigen::VectorXd warm;
        /** The Laplace model of the counts as of the last solve, and the rows the journal
         *  changed since (all: a decay or a clear changed every row). */
        std::optional<learning::LaplaceModel> model;
        learning::ChangedRows changed;
        std::optional<LearnedReward> reward; ///< the last fit, where the next one starts
    };
    void run();

    LearningNpc& npc_;
    std::vector<JournalEntry> journal_; // written by the game thread only
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable idle_;
    std::vector<JournalEntry> inbox_;                 // guarded by mutex_
    bool solveRequested_ = false;                     // guarded
    bool busy_ = false;                               // guarded
    bool stop_ = false;                               // guarded
    std::int64_t requestTick_ = 0;                    // guarded
    std::size_t requestEntries_ = 0;                  // guarded: inbox_ entries the solve sees
    std::array<std::optional<SolvedPolicy>, 2> done_; // guarded
    bool hasDone_ = false;                            // guarded
    std::vector<Level> levels_;                       // worker thread only, after construction
    learning::LevelSolveSettings settings_;           // the npc config's, worker thread only
    std::int64_t solves_ = 0;
    std::atomic<std::int64_t> incrementalModels_{0};
    double lastSolveMs_ = 0;
    std::thread thread_;
};

} // namespace dodge::agent
