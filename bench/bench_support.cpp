/** @file Benchmark models from the engine, the dense reference, and main(). */
#include "bench_support.hpp"

#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <map>
#include <mutex>

namespace dodge::bench {

core::GameConfig arenaFor(int G) {
    core::GameConfig gc;
    gc.seed = kSeed;
    gc.width = std::max(gc.width, 4 * G);
    gc.height = std::max(gc.height, 3 * G);
    return gc;
}

std::string generatedName(ModelKey key) {
    return key.ego ? "ego" : "paper-G" + std::to_string(key.G);
}

agent::MdpLevel& Generated::level() const {
    return key.ego ? *npc->egoLevel() : npc->zoneLevel();
}

void Generated::observeMore(std::uint64_t observations) {
    const std::uint64_t target = level().experience().recordCount() + observations;
    while (level().experience().recordCount() < target) {
        agent::play(world, *player, *npc, npc.get(), 1);
    }
}

Generated& generated(ModelKey key) {
    static std::mutex mutex;
    static std::map<std::pair<bool, int>, std::unique_ptr<Generated>> cache;
    std::lock_guard lock(mutex);
    auto& slot = cache[{key.ego, key.ego ? 0 : key.G}];
    if (!slot) {
        auto g = std::make_unique<Generated>();
        g->key = key;
        g->name = generatedName(key);
        const core::GameConfig gc = key.ego ? arenaFor(5) : arenaFor(key.G);
        g->world = core::makeWorld(gc);
        agent::AgentConfig cfg;
        cfg.state = key.ego ? agent::StateKind::Ego : agent::StateKind::Paper;
        cfg.zones = key.ego ? 5 : key.G;
        g->npc = std::make_unique<agent::LearningNpc>(cfg, g->world.arena, kSeed);
        g->npc->setMode(agent::Mode::Fsm);
        g->player = std::make_unique<control::Sidestepper>(core::deriveSeed(kSeed, 1));
        agent::play(g->world, *g->player, *g->npc, g->npc.get(), kTrainTicks);
        g->experience = std::make_unique<learning::Experience>(g->level().experience());
        g->humanActions = g->level().humanActions();
        slot = std::move(g);
    }
    return *slot;
}

std::size_t DenseModel::bytes() const {
    std::size_t n = 0;
    for (const Eigen::MatrixXd& m : T) {
        n += static_cast<std::size_t>(m.size()) * sizeof(double);
    }
    return n;
}

DenseModel denseModel(const learning::LaplaceModel& model) {
    const std::size_t S = model.stateCount();
    const auto n = static_cast<Eigen::Index>(S);
    DenseModel d;
    d.T.assign(model.actionCount(), Eigen::MatrixXd());
    const double alphaS = model.alpha() * static_cast<double>(S);
    for (std::size_t a = 0; a < model.actionCount(); ++a) {
        Eigen::MatrixXd& T = d.T[a];
        T.setZero(n, n);
        for (std::size_t s = 0; s < S; ++s) {
            const double total = model.visits(s, a) + alphaS;
            const auto row = static_cast<Eigen::Index>(s);
            if (total == 0.0) {
                T(row, row) = 1.0;
                continue;
            }
            T.row(row).setConstant(model.alpha() / total);
            for (const auto succ : model.successors(s, a)) {
                T(row, static_cast<Eigen::Index>(succ.s1)) = (succ.count + model.alpha()) / total;
            }
        }
    }
    return d;
}

DenseSolution
denseSolve(const DenseModel& dense, const learning::Rewards& R, double gamma, double epsilon) {
    DenseSolution out;
    out.V = Eigen::VectorXd::Zero(R.rows());
    out.Q.resize(R.rows(), R.cols());
    for (;;) {
        for (std::size_t a = 0; a < dense.T.size(); ++a) {
            const auto col = static_cast<Eigen::Index>(a);
            out.Q.col(col).noalias() = R.col(col) + gamma * (dense.T[a] * out.V);
        }
        const Eigen::VectorXd next = out.Q.rowwise().maxCoeff();
        const double residual = (next - out.V).cwiseAbs().maxCoeff();
        out.V = next;
        ++out.sweeps;
        if (residual <= epsilon) {
            return out;
        }
    }
}

} // namespace dodge::bench

int main(int argc, char** argv) {
    dodge::bench::registerSolveBenchmarks();
    dodge::bench::registerRecordBenchmarks();
    dodge::bench::registerTickBenchmarks();
    dodge::bench::registerLatencyBenchmarks();
    dodge::bench::registerRenderBenchmarks();
    dodge::bench::registerIrlBenchmarks();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
        return 1;
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
