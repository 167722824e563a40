// The background policy solver: journal replay on a worker thread, install between ticks.
#include "dodge/agent/background_solver.hpp"

#include <chrono>

#ifdef __linux__
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace dodge::agent {

namespace {
std::vector<MdpLevel*> levelsOf(LearningNpc& npc) {
    std::vector<MdpLevel*> v{&npc.zoneLevel()};
    if (npc.egoLevel() != nullptr) {
        v.push_back(npc.egoLevel());
    }
    return v;
}
} // namespace

BackgroundSolver::BackgroundSolver(LearningNpc& npc)
    : npc_(npc), settings_(solveSettings(npc.config())) {
    const auto levels = levelsOf(npc);
    for (std::size_t i = 0; i < levels.size(); ++i) {
        MdpLevel& l = *levels[i];
        const auto S = static_cast<std::size_t>(l.numStates());
        const auto A = static_cast<std::size_t>(l.numActions());
        Level copy{
            l.counts(), &l.shape(), {}, std::nullopt, learning::ChangedRows(S, A), std::nullopt};
        if (l.solved()) {
            copy.warm = l.solved()->values;
            copy.reward = l.solved()->reward;
        }
        levels_.push_back(std::move(copy));
        l.setJournal(&journal_, static_cast<int>(i));
    }
    journal_.reserve(4096);
    inbox_.reserve(4096);
    thread_ = std::thread([this] { run(); });
}

BackgroundSolver::~BackgroundSolver() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
    for (MdpLevel* l : levelsOf(npc_)) {
        l->setJournal(nullptr, 0);
    }
}

bool BackgroundSolver::submit(bool solve, std::int64_t tick) {
    bool accepted = true;
    {
        std::lock_guard lock(mutex_);
        if (inbox_.empty()) {
            inbox_.swap(journal_); // O(1); the emptied inbox keeps its capacity for the next
        } else {
            inbox_.insert(inbox_.end(), journal_.begin(), journal_.end());
            journal_.clear();
        }
        if (solve) {
            if (busy_ || solveRequested_) {
                accepted = false;
            } else {
                solveRequested_ = true;
                requestTick_ = tick;
                requestEntries_ = inbox_.size(); // the solve sees these, not what comes later
            }
        }
    }
    if (solve && accepted) {
        // The model the worker will solve is the one as of now: count changes from here.
        for (MdpLevel* l : levelsOf(npc_)) {
            l->markSolving();
        }
    }
    wake_.notify_one();
    return accepted;
}

bool BackgroundSolver::install() {
    std::optional<Result> done = take();
    if (!done) {
        return false;
    }
    install(std::move(*done));
    return true;
}

std::optional<BackgroundSolver::Result> BackgroundSolver::take() {
    std::lock_guard lock(mutex_);
    if (!hasDone_) {
        return std::nullopt;
    }
    hasDone_ = false;
    return std::move(done_);
}

void BackgroundSolver::install(Result done) {
    const auto levels = levelsOf(npc_);
    for (std::size_t i = 0; i < levels.size(); ++i) {
        if (done[i]) {
            lastSolveMs_ = done[i]->solveMs;
            levels[i]->setSolved(std::move(*done[i]));
        }
    }
    ++solves_;
}

void BackgroundSolver::waitIdle() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [&] { return !busy_ && !solveRequested_; });
}

bool BackgroundSolver::solving() const {
    std::lock_guard lock(mutex_);
    return busy_ || solveRequested_;
}

void BackgroundSolver::run() {
#ifdef __linux__
    // Niceness is per thread on Linux: the worker yields a shared core to the game thread (and
    // the terminal), so a solve never delays a tick. Best effort: a failure changes nothing else.
    (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), kWorkerNice);
#endif
    std::vector<JournalEntry> work;
    work.reserve(4096);
    for (;;) {
        bool solve = false;
        std::int64_t tick = 0;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || !inbox_.empty() || solveRequested_; });
            if (stop_) {
                return;
            }
            work.swap(inbox_);
            solve = solveRequested_;
            if (solve && requestEntries_ < work.size()) {
                // Entries journaled after the request (a worker that woke late) belong to the
                // next round: the solve is of the model as of its submit, whatever the timing.
                inbox_.assign(work.begin() + static_cast<std::ptrdiff_t>(requestEntries_),
                              work.end());
                work.erase(work.begin() + static_cast<std::ptrdiff_t>(requestEntries_), work.end());
            }
            solveRequested_ = false;
            busy_ = solve;
            tick = requestTick_;
        }
        for (const JournalEntry& e : work) {
            Level& l = levels_[e.level];
            l.counts.apply(e);
            l.changed.note(e);
        }
        work.clear();
        if (!solve) {
            continue;
        }
        std::array<std::optional<SolvedPolicy>, 2> result;
        for (std::size_t i = 0; i < levels_.size(); ++i) {
            Level& l = levels_[i];
            const auto t0 = std::chrono::steady_clock::now();
            if (l.changed.all() || !l.model) {
                const std::size_t S = l.counts.experience.stateCount();
                l.model.emplace(l.counts.experience, learning::alphaOr(settings_.alpha, S));
            } else {
                // O(changed rows) in the usual case
                l.model->update(l.counts.experience, l.changed.rows());
                ++incrementalModels_;
            }
            l.changed.clear();
            const double modelMs =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
            result[i] = learning::solveExperience(l.counts.experience,
                                                  l.counts.humanActions.values(),
                                                  settings_,
                                                  true,
                                                  l.warm.size() > 0 ? &l.warm : nullptr,
                                                  tick,
                                                  &*l.model,
                                                  l.shape,
                                                  l.counts.optionsOrNull(),
                                                  l.reward ? &*l.reward : nullptr);
            result[i]->solveMs += modelMs;
            l.warm = result[i]->values;
            l.reward = result[i]->reward;
        }
        {
            std::lock_guard lock(mutex_);
            done_ = std::move(result);
            hasDone_ = true;
            busy_ = false;
        }
        idle_.notify_all();
    }
}

} // namespace dodge::agent
