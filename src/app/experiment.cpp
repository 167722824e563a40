// The experiment runner: train once per (state, demonstrator, seed), evaluate every condition.
#include "dodge/app/experiment.hpp"

#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/external_controller.hpp"
#include "dodge/control/fsm_controller.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace dodge::app {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/** FNV-1a: a stable salt from a name (the list position must not enter any seed). */
std::uint64_t nameSalt(std::string_view s) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (char c : s) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;
    }
    return h;
}

enum Salt : std::uint64_t { kTrainPlayer = 1, kTrainNpc = 2, kEvalPlayer = 3, kEvalNpc = 4 };

/** Uniform random moves among N, E, S, W; throws by the FSM's rule like every other condition. */
class RandomMover final : public control::Controller {
public:
    RandomMover(std::uint64_t seed, const control::FsmController::Params& p)
        : rng_(seed), fsm_(core::deriveSeed(seed, 0xf5), p) {}
    core::Command decide(const core::World& world, int self) override {
        const core::Dir move = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
        return {move, fsm_.throwFor(world, self, move)};
    }
    std::string_view name() const override { return "random-mover"; }

private:
    core::Rng rng_;
    control::FsmController fsm_;
};

/** Wraps a controller and records, per tick, its situation before the move and the move. */
class Recording final : public control::Controller {
public:
    Recording(control::Controller& inner, std::vector<agent::metrics::Sample>& out)
        : inner_(&inner), out_(&out) {}
    core::Command decide(const core::World& world, int self) override {
        agent::metrics::Sample s;
        s.situation = agent::metrics::situationOf(world, self);
        s.threat = agent::metrics::threatOnLine(world, self);
        s.before = world.chars[static_cast<std::size_t>(self)].pos;
        s.newMatch = newMatch_;
        newMatch_ = false;
        const core::Command c = inner_->decide(world, self);
        s.move = c.move;
        out_->push_back(s);
        return c;
    }
    std::string_view name() const override { return inner_->name(); }
    void reset() override {
        inner_->reset();
        newMatch_ = true;
    }

private:
    control::Controller* inner_;
    std::vector<agent::metrics::Sample>* out_;
    bool newMatch_ = false;
};

/** A fresh NPC for evaluation carrying what `trained` learned (counts and solved policy). */
std::unique_ptr<agent::LearningNpc> evalLearner(const agent::AgentConfig& cfg,
                                                const core::Arena& arena,
                                                std::uint64_t seed,
                                                const agent::LearningNpc& trained) {
    auto npc = std::make_unique<agent::LearningNpc>(cfg, arena, seed);
    npc->copyLearning(trained);
    return npc;
}

TrainingCost costOf(const agent::LearningNpc& l) {
    TrainingCost c;
    c.observations = l.observations();
    c.zonePairs = l.zoneLevel().experience().distinctPairs();
    if (l.zoneLevel().solved()) {
        c.zoneSweeps = l.zoneLevel().solved()->sweeps;
    }
    if (const agent::MdpLevel* e = l.egoLevel()) {
        c.egoPairs = e->experience().distinctPairs();
        if (e->solved()) {
            c.egoSweeps = e->solved()->sweeps;
        }
    }
    return c;
}

struct Unit {
    std::size_t state;
    std::size_t demonstrator;
    int seed;
};

/** One (state, demonstrator, seed): train, solve, evaluate every condition from a copy. */
void runUnit(const ExperimentOptions& o,
             const Unit& u,
             std::vector<RunResult>& results,
             std::vector<TimingRow>& timings) {
    const std::string& demo = o.demonstrators[u.demonstrator];
    const std::string& spec =
        u.demonstrator < o.demonstratorSpecs.size() && !o.demonstratorSpecs[u.demonstrator].empty()
            ? o.demonstratorSpecs[u.demonstrator]
            : demo;
    const auto makeDemo = [&](std::uint64_t seed) {
        auto c = control::makePlayer(spec, seed, o.botTimeout, o.botLog);
        if (!c) {
            throw std::invalid_argument("unknown demonstrator '" + spec + "'");
        }
        return c;
    };
    agent::AgentConfig cfg = o.agent;
    cfg.state = o.states[u.state];
    core::GameConfig game = o.game;
    game.seed = gameSeedFor(o.game.seed, u.seed);
    const std::uint64_t unit = unitSeed(game.seed, demo);

    // 1. Training: the demonstrator plays the human's side, the FSM drives the NPC, the learner
    //    observes both sides.
    auto t0 = Clock::now();
    core::World world = core::makeWorld(game);
    auto trainer = makeDemo(core::deriveSeed(unit, kTrainPlayer));
    agent::LearningNpc learner(cfg, world.arena, core::deriveSeed(unit, kTrainNpc));
    learner.setMode(agent::Mode::Fsm);
    // The distance the demonstrator keeps from the FSM in training (issue 16's reference).
    double trainDistanceSum = 0;
    std::int64_t trainDistanceTicks = 0;
    const auto trainObserver = [&](const core::World& after,
                                   const std::array<core::Command, 2>&,
                                   const core::TickEvents&) {
        trainDistanceSum += core::manhattan(after.chars[0].pos, after.chars[1].pos);
        ++trainDistanceTicks;
    };
    agent::play(world, *trainer, learner, &learner, o.trainTicks, trainObserver);
    const double trainDistance =
        agent::metrics::ratio(trainDistanceSum, static_cast<double>(trainDistanceTicks));
    timings.push_back({u.state, u.demonstrator, u.seed, "train", msSince(t0)});

    // 2. The policy.
    learner.computePolicy(o.trainTicks);
    timings.push_back(
        {u.state, u.demonstrator, u.seed, "solve-zone", learner.zoneLevel().solved()->solveMs});
    if (const agent::MdpLevel* e = learner.egoLevel()) {
        timings.push_back({u.state, u.demonstrator, u.seed, "solve-ego", e->solved()->solveMs});
    }
    const TrainingCost trainedCost = costOf(learner);

    // Movement metrics on the learner's own zones: "stuck between two grid elements" is about
    // its grid. Compare different G by cell coverage, which needs no grid.
    const agent::ZoneGrid zones(world.arena, cfg.zones);
    const int freeCells = world.arena.freeCount();

    // 3. Evaluation: each condition from a copy of the trained world, against the same
    //    demonstrator stream (common random numbers across conditions).
    for (std::size_t ci = 0; ci < o.conditions.size(); ++ci) {
        const Condition& cond = o.conditions[ci];
        t0 = Clock::now();
        core::World w = world;
        auto player =
            o.evalAgainst.empty()
                ? makeDemo(core::deriveSeed(unit, kEvalPlayer))
                : control::makeDemonstrator(o.evalAgainst, core::deriveSeed(unit, kEvalPlayer));
        const std::uint64_t npcSeed = core::deriveSeed(unit, kEvalNpc);
        std::unique_ptr<control::Controller> npc;
        agent::LearningNpc* learned = nullptr;
        TrainingCost cost = trainedCost;
        agent::AgentConfig ec = cfg;
        if (cond.kind == Condition::Kind::Hybrid) {
            ec.mdpShare = cond.share;
        }
        switch (cond.kind) {
        case Condition::Kind::Random:
            npc = std::make_unique<RandomMover>(npcSeed, cfg.fsm);
            break;
        case Condition::Kind::Fsm: {
            auto l = std::make_unique<agent::LearningNpc>(ec, w.arena, npcSeed);
            l->setMode(agent::Mode::Fsm);
            npc = std::move(l);
            break;
        }
        case Condition::Kind::Untrained: {
            auto l = std::make_unique<agent::LearningNpc>(ec, w.arena, npcSeed);
            l->computePolicy(0);
            l->setMode(agent::Mode::Mdp);
            cost = costOf(*l);
            learned = l.get();
            npc = std::move(l);
            break;
        }
        case Condition::Kind::Mdp:
        case Condition::Kind::MdpFsm:
        case Condition::Kind::Hybrid: {
            auto l = evalLearner(ec, w.arena, npcSeed, learner);
            l->setMode(cond.kind == Condition::Kind::Mdp      ? agent::Mode::Mdp
                       : cond.kind == Condition::Kind::MdpFsm ? agent::Mode::MdpFsm
                                                              : agent::Mode::Hybrid);
            learned = l.get();
            npc = std::move(l);
            break;
        }
        }

        agent::metrics::Trajectory traj;
        const auto expected =
            static_cast<std::size_t>(std::min<std::int64_t>(o.evalTicks, 1 << 22));
        traj.samples[0].reserve(expected);
        traj.samples[1].reserve(expected);
        traj.flags.reserve(expected);
        Recording recPlayer(*player, traj.samples[0]);
        Recording recNpc(*npc, traj.samples[1]);
        const auto observer = [&traj](const core::World& after,
                                      const std::array<core::Command, 2>&,
                                      const core::TickEvents& ev) {
            for (std::size_t i = 0; i < 2; ++i) {
                traj.samples[i].back().pos = after.chars[i].pos;
            }
            for (int b = 0; b < ev.endedCount; ++b) {
                traj.ballEnds.push_back(ev.ended[static_cast<std::size_t>(b)]);
            }
            traj.flags.push_back({ev.threw[0] || ev.threw[1], agent::metrics::throwingLine(after)});
        };
        const agent::PlayStats stats =
            agent::play(w, recPlayer, recNpc, nullptr, o.evalTicks, observer);
        traj.thrown = stats.thrown;
        traj.hitsTaken = stats.hitsTaken;
        traj.ticks = stats.ticks;

        RunResult r;
        r.key = {u.state, ci, u.demonstrator, u.seed};
        r.gameSeed = game.seed;
        r.npc =
            agent::metrics::summarize(traj, core::kNpc, zones, freeCells, cfg.rewards.safeCells);
        r.demo =
            agent::metrics::summarize(traj, core::kPlayer, zones, freeCells, cfg.rewards.safeCells);
        r.cost = cost;
        r.trainDistance = trainDistance;
        if (learned != nullptr && cond.kind != Condition::Kind::MdpFsm) {
            r.policyShare = agent::metrics::ratio(
                static_cast<double>(learned->policyMoves()),
                static_cast<double>(learned->policyMoves() + learned->fallbackMoves()));
        }
        results.push_back(std::move(r));
        timings.push_back({u.state, u.demonstrator, u.seed, "eval:" + cond.name, msSince(t0)});
    }
}

} // namespace

std::optional<Condition> parseCondition(std::string_view s, double defaultShare) {
    using K = Condition::Kind;
    static constexpr std::array<std::pair<std::string_view, K>, 6> kNames{
        {{"random", K::Random},
         {"fsm", K::Fsm},
         {"mdp", K::Mdp},
         {"mdp-fsm", K::MdpFsm},
         {"hybrid", K::Hybrid},
         {"untrained", K::Untrained}}};
    for (const auto& [name, kind] : kNames) {
        if (s == name) {
            return Condition{kind, kind == K::Hybrid ? defaultShare : 0.0, std::string(name)};
        }
    }
    constexpr std::string_view kHybrid = "hybrid:";
    if (s.substr(0, kHybrid.size()) == kHybrid) {
        const std::string_view num = s.substr(kHybrid.size());
        double p = -1;
        const auto r = std::from_chars(num.data(), num.data() + num.size(), p);
        if (r.ec != std::errc{} || r.ptr != num.data() + num.size() || !(p >= 0 && p <= 1)) {
            return std::nullopt;
        }
        return Condition{K::Hybrid, p, fmt::format("hybrid:{:g}", p)};
    }
    return std::nullopt;
}

std::vector<std::string> defaultConditionNames() {
    return {"random", "fsm", "mdp", "mdp-fsm", "hybrid", "untrained"};
}

std::uint64_t gameSeedFor(std::uint64_t base, int seed) {
    return core::deriveSeed(base, static_cast<std::uint64_t>(seed));
}

std::uint64_t unitSeed(std::uint64_t gameSeed, std::string_view demonstrator) {
    return core::deriveSeed(gameSeed, nameSalt(demonstrator));
}

ExperimentResults runExperiment(const ExperimentOptions& o) {
    const auto t0 = Clock::now();
    std::vector<Unit> units;
    for (std::size_t s = 0; s < o.states.size(); ++s) {
        for (std::size_t d = 0; d < o.demonstrators.size(); ++d) {
            for (int seed = 1; seed <= o.seeds; ++seed) {
                units.push_back({s, d, seed});
            }
        }
    }
    std::vector<std::vector<RunResult>> results(units.size());
    std::vector<std::vector<TimingRow>> timings(units.size());
    std::atomic<std::size_t> next{0};
    std::mutex failedMutex;
    std::exception_ptr failed; // the first unit that threw (a bad bot): rethrown after the join
    const auto worker = [&] {
        for (std::size_t i = next++; i < units.size(); i = next++) {
            try {
                runUnit(o, units[i], results[i], timings[i]);
            } catch (...) {
                const std::lock_guard lock(failedMutex);
                if (!failed) {
                    failed = std::current_exception();
                }
                next = units.size(); // the other workers stop after their unit
            }
        }
    };
    const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(units.size())));
    std::vector<std::thread> threads;
    for (int j = 1; j < jobs; ++j) {
        threads.emplace_back(worker);
    }
    worker();
    for (auto& t : threads) {
        t.join();
    }
    if (failed) {
        std::rethrow_exception(failed);
    }

    ExperimentResults out;
    out.jobs = jobs;
    for (std::size_t i = 0; i < units.size(); ++i) {
        for (auto& r : results[i]) {
            out.runs.push_back(std::move(r));
        }
        for (auto& t : timings[i]) {
            out.timings.push_back(std::move(t));
        }
    }
    // Canonical order: state, condition, demonstrator, seed (as listed); independent of jobs.
    std::stable_sort(out.runs.begin(), out.runs.end(), [](const RunResult& a, const RunResult& b) {
        return std::tie(a.key.state, a.key.condition, a.key.demonstrator, a.key.seed) <
               std::tie(b.key.state, b.key.condition, b.key.demonstrator, b.key.seed);
    });
    out.wallMs = msSince(t0);
    return out;
}

} // namespace dodge::app
