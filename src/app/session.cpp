// Session: world + keyboard player + learning NPC, ticked by the interactive loop.
#include "dodge/app/session.hpp"

#include "dodge/agent/background_solver.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/tick_driver.hpp"
#include "dodge/app/recorder.hpp"
#include "dodge/app/replay.hpp"
#include "dodge/app/save_session.hpp"
#include "dodge/app/trace.hpp"
#include "dodge/control/external_controller.hpp"
#include "dodge/ui/key_table.hpp"

#include <fmt/format.h>

namespace dodge::app {

Session::Options playSessionOptions(const GameOptions& o) {
    Session::Options so;
    // Every run setting (kRunSettings). trainTicks is kept with a save too: a save made during
    // training trains on until its ticksObserved reaches trainTicks (a save with a policy plays
    // it at once: hasPolicy() is true).
    static_cast<RunOptions&>(so) = o;
    so.game = o.game;
    so.agent = o.agent;
    so.background = true;
    return so;
}

Session::Session(Options options) : Session(options, nullptr) {}

Session::Session(Options options, std::unique_ptr<agent::LearningNpc> npc)
    : options_(std::move(options)), world_(core::makeWorld(options_.game)), npc_(std::move(npc)) {
    if (!npc_) {
        npc_ =
            std::make_unique<agent::LearningNpc>(options_.agent, world_.arena, options_.game.seed);
    }
    npc_->setMode(options_.mode);
    if (options_.background) {
        solver_ = std::make_unique<agent::BackgroundSolver>(*npc_);
    }
    driver_ = std::make_unique<agent::TickDriver>(world_, playerSide_, npcSide_, npc_.get());
    driver_->setTraining(options_.trainTicks, [this] {
        solve();
        flash_ =
            fmt::format("policy computed: the NPC now plays {}", agent::modeName(npc_->mode()));
    });
    driver_->setObserver(
        [this](const core::World&, const agent::Commands& cmds, const core::TickEvents& ev) {
            if (recorder_ != nullptr) {
                recorder_->add(cmds[0], cmds[1]);
            }
            ++unsavedTicks_;
            for (int i = 0; i < ev.endedCount; ++i) {
                const core::BallEnd& end = ev.ended[static_cast<std::size_t>(i)];
                if (end.owner != core::kPlayer) {
                    continue;
                }
                if (curveFill_ == 100) {
                    curve_.push_back(0);
                    curveFill_ = 0;
                }
                ++curveFill_;
                curve_.back() += end.hit ? 1 : 0;
            }
        });
}

core::Command Session::Side::decide(const core::World& world, int self) {
    Session& s = session_;
    if (side_ == core::kPlayer) {
        return s.watching_ ? s.botDecide(s.player_, self) : s.keyboard_.decide(world, self);
    }
    return s.hasNpcDriver_ ? s.botDecide(s.npcDriver_, self) : s.npc_->decide(world, self);
}

void Session::Side::reset() {
    // The keyboard keeps its state across matches; the learner is reset by the driver.
    std::unique_ptr<control::Controller>& bot =
        side_ == core::kPlayer ? session_.player_ : session_.npcDriver_;
    if (bot) {
        bot->reset();
    }
}

Session::~Session() = default;

core::TickEvents Session::tick() {
    if (world_.matchOver) {
        return {};
    }
    installSolve();
    const agent::Tick t = driver_->tick(); // the observer above records and draws the curve
    if (!t.trained && npc_->hasPolicy()) {
        online();
    }
    if (tracer_ != nullptr) {
        tracer_->add(world_, t.commands, *npc_);
    }
    if (saves_ != nullptr) {
        if (saves_->autosaveIfDue(*npc_, world_.tick)) {
            markSaved();
        }
        if (const core::Status error = saves_->takeError(); !error) {
            flash_ = error.message();
        }
    }
    return t.events;
}

void Session::installSolve() {
    if (!solver_) {
        return;
    }
    if (schedule_ != nullptr) {
        if (const std::optional<std::int64_t> request = schedule_->installAt(world_.tick)) {
            solver_->install(schedule_->takeHeld(*request));
            lastSolveTick_ = world_.tick;
        }
        return;
    }
    std::optional<agent::BackgroundSolver::Result> done = solver_->take();
    if (!done) {
        return;
    }
    const std::int64_t request = (*done)[0] ? (*done)[0]->tickAtSolve : -1;
    solver_->install(std::move(*done));
    lastSolveTick_ = world_.tick; // a finished background solve, swapped in between ticks
    note(fmt::format("install {}", request));
}

void Session::note(std::string_view what) {
    if (recorder_ != nullptr && schedule_ == nullptr) {
        recorder_->event(fmt::format("{} {}", world_.tick, what));
    }
}

void Session::online() {
    if (!solver_) {
        return;
    }
    // D costs O(changed pairs); every 10 ticks is plenty at 10 tps.
    if (world_.tick % 10 == 0) {
        divergence_ = npc_->zoneLevel().divergence();
        if (npc_->egoLevel() != nullptr) {
            divergence_ = std::max(divergence_, npc_->egoLevel()->divergence());
        }
        bool due = divergence_ >= options_.klThreshold &&
                   world_.tick - lastSubmitTick_ >= options_.minSolveInterval;
        if (schedule_ != nullptr) {
            due = schedule_->submitAt(world_.tick); // as recorded, after the previous one ended
            if (due) {
                solver_->waitIdle();
            }
        }
        if (due && solver_->submit(true, world_.tick)) {
            lastSubmitTick_ = world_.tick;
            divergence_ = 0;
            note("submit");
            if (schedule_ != nullptr) {
                solver_->waitIdle(); // held until the recorded install tick
                if (std::optional<agent::BackgroundSolver::Result> done = solver_->take()) {
                    schedule_->hold(world_.tick, std::move(*done));
                }
            }
        } else if (world_.tick % 100 == 0) {
            solver_->submit(false, world_.tick); // keep the worker's copy (and the journal) short
        }
    }
}

void Session::solve() {
    // The paper's Jacobi value iteration, on the game thread: used for the first policy and the
    // `c` key (a few milliseconds at the default sizes). The background solver then warm-starts.
    // A learned reward's first fit gets an update's budget here (tens of ms, not a second):
    // the background solver's re-solves continue it.
    npc_->computePolicy(world_.tick, solver_ ? agent::kWarmIrlIterations : -1);
    if (solver_) {
        solver_->submit(false, world_.tick);
    }
    ++syncSolves_;
    lastSolveTick_ = world_.tick;
    divergence_ = 0;
}

void Session::waitForSolver() {
    if (solver_) {
        solver_->waitIdle();
    }
}

void Session::startNextMatch() {
    note("restart");
    driver_->startNextMatch();
}

void Session::setPlayer(std::unique_ptr<control::Controller> player) {
    player_ = std::move(player);
    watching_ = player_ != nullptr;
}

void Session::setNpcDriver(std::unique_ptr<control::Controller> npc) {
    npcDriver_ = std::move(npc);
    hasNpcDriver_ = npcDriver_ != nullptr;
}

core::Command Session::botDecide(std::unique_ptr<control::Controller>& bot, int side) {
    if (!bot) {
        return {}; // a bot that failed: its side stands still
    }
    try {
        return bot->decide(world_, side);
    } catch (const control::BotError& e) {
        botError_ = e.what();
        flash_ = fmt::format("{} stands still: its bot failed at tick {}: {}",
                             side == core::kPlayer ? "the player" : "the NPC",
                             e.tick(),
                             e.detail());
        bot.reset(); // ends its process group now
        return {};
    }
}

std::string Session::modeName() const {
    if (!npc_->hasPolicy()) {
        return "fsm (training)";
    }
    return std::string(agent::modeName(npc_->mode()));
}

std::vector<std::string> Session::statusItems() const {
    std::vector<std::string> items;
    items.push_back(fmt::format("obs {}", npc_->observations()));
    if (!npc_->hasPolicy()) {
        if (options_.trainTicks > 0) {
            items.push_back(
                fmt::format("training {}/{}", npc_->ticksObserved(), options_.trainTicks));
        } else {
            items.push_back("no policy yet: press c");
        }
    } else {
        const double ageSeconds =
            static_cast<double>(world_.tick - lastSolveTick_) / std::max(1.0, options_.tps);
        items.push_back(fmt::format("policy {:.0f}s old", ageSeconds));
        if (solver_) {
            items.push_back(fmt::format("D {:.3f}/{:.3f}{}",
                                        divergence_,
                                        options_.klThreshold,
                                        solver_->solving() ? " solving" : ""));
        }
    }
    if (npc_->config().mistakes > 0) {
        items.push_back(fmt::format("mistakes {:.0f}%", npc_->config().mistakes * 100));
    }
    return items;
}

std::optional<std::string> Session::takeFlash() {
    auto f = std::move(flash_);
    flash_.reset();
    return f;
}

std::optional<std::string> Session::handleKey(int key) {
    auto setMode = [&](agent::Mode m) -> std::string {
        npc_->setMode(m);
        note(fmt::format("mode {}", agent::modeName(m)));
        if (!npc_->hasPolicy()) {
            return fmt::format("mode {} (no policy yet: the FSM plays; press c to compute one)",
                               agent::modeName(m));
        }
        return fmt::format("mode {}", agent::modeName(m));
    };
    switch (ui::sessionCommand(key)) {
    case ui::SessionCommand::ModeFsm:
        return setMode(agent::Mode::Fsm);
    case ui::SessionCommand::ModeMdp:
        return setMode(agent::Mode::Mdp);
    case ui::SessionCommand::ModeMdpFsm:
        return setMode(agent::Mode::MdpFsm);
    case ui::SessionCommand::ModeHybrid:
        return setMode(agent::Mode::Hybrid);
    case ui::SessionCommand::CycleMode: {
        const int next = (static_cast<int>(npc_->mode()) + 1) % 4;
        return setMode(static_cast<agent::Mode>(next));
    }
    case ui::SessionCommand::Solve:
        solve();
        note("solve");
        return fmt::format("policy computed from {} observations", npc_->observations());
    case ui::SessionCommand::Easier:
    case ui::SessionCommand::Harder: {
        const bool easier = ui::sessionCommand(key) == ui::SessionCommand::Easier;
        double& m = npc_->mutableConfig().mistakes;
        m = std::clamp(m + (easier ? 0.05 : -0.05), 0.0, 1.0);
        note(fmt::format("mistakes {}", m)); // fmt's shortest form reads back exactly
        return fmt::format("NPC mistakes {:.0f}% ({})", m * 100, easier ? "easier" : "harder");
    }
    case ui::SessionCommand::Reset: // the loop asks first, then calls resetLearning()
    case ui::SessionCommand::None:
        return std::nullopt;
    }
    return std::nullopt;
}

std::string Session::resetLearning() {
    std::string kept;
    if (saves_ != nullptr) {
        const core::Result<std::string> b = saves_->backupBeforeReset(*npc_, world_.tick);
        if (!b) {
            return "not reset: could not keep a backup (" + b.message() + ")";
        }
        kept = "; the old learning is kept in " + *b;
    }
    npc_->clearLearning();
    note("reset");
    unsavedTicks_ = 1;
    return "learning cleared: the FSM trains again" + kept;
}

core::Status Session::retrySave() {
    if (saves_ == nullptr) {
        return core::Status::fail("there is no save file");
    }
    if (core::Status e = saves_->saveNow(*npc_, world_.tick); !e) {
        return e;
    }
    saves_->clearWriteFailed();
    markSaved();
    return {};
}

std::vector<KeyHelp> Session::keyHelp() const {
    std::vector<KeyHelp> out;
    for (const ui::HelpLine& h : ui::keyHelp(ui::KeyContext::Session)) {
        out.push_back({h.keys, h.what});
    }
    if (watching()) {
        for (const ui::HelpLine& h : ui::keyHelp(ui::KeyContext::Watch)) {
            out.push_back({h.keys, h.what});
        }
    }
    return out;
}

OnlineStatus Session::onlineStatus() const {
    OnlineStatus st;
    st.divergence = divergence_;
    st.threshold = options_.klThreshold;
    st.solving = solver_ && solver_->solving();
    st.solves = syncSolves_ + (solver_ ? solver_->solves() : 0);
    if (npc_->hasPolicy()) {
        st.policyTick = npc_->zoneLevel().solved()->tickAtSolve;
        st.lastSolveMs = npc_->zoneLevel().solved()->solveMs;
        if (npc_->egoLevel() != nullptr) {
            st.lastSolveMs += npc_->egoLevel()->solved()->solveMs;
        }
    }
    return st;
}

bool Session::unsavedLearning() const {
    if (npc_->observations() == 0) {
        return false;
    }
    // With a save the game writes it on the way out, so only a failing save (its last background
    // write failed) would lose learning: what came since the last good write.
    return saves_ != nullptr ? saves_->lastWriteFailed() : unsavedTicks_ > 0;
}

} // namespace dodge::app
