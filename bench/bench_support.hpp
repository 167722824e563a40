/** @file Shared by the benchmarks: models generated with the engine, a dense reference solver. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/core/world.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/rewards.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dodge::bench {

/** Ticks of FSM play that generate every benchmark model, and their seed. */
inline constexpr std::int64_t kTrainTicks = 1'000'000;
inline constexpr std::uint64_t kSeed = 7;

/** Which learned model: the paper's zone state at G, or the default egocentric one. */
struct ModelKey {
    bool ego = false;
    int G = 5;
    friend bool operator==(const ModelKey&, const ModelKey&) = default;
};

/** The arena for G zones: zones of at least 4 x 3 cells, never smaller than the default 25 x 15. */
core::GameConfig arenaFor(int G);

/**
 * A model learned the way the game learns one: an FSM NPC (training mode) against the
 * sidestepper demonstrator for kTrainTicks ticks, both sides observed. The npc and world are
 * kept so that play can continue (warm re-solves after new observations).
 */
struct Generated {
    ModelKey key;
    std::string name; ///< "paper-G5" or "ego"
    core::World world;
    std::unique_ptr<agent::LearningNpc> npc;
    std::unique_ptr<control::Controller> player;

    /** The level's counts right after training, frozen: every solve benchmark uses these. */
    std::unique_ptr<learning::Experience> experience;
    learning::StateActionMatrix humanActions;

    /** The live level (it moves on with observeMore()). */
    agent::MdpLevel& level() const;
    int states() const { return static_cast<int>(experience->stateCount()); }
    /** alpha = 1 when `one`, else the default 1/|S|. */
    double alpha(bool one) const { return one ? 1.0 : 1.0 / states(); }
    learning::LaplaceModel model(bool alphaOne) const { return {*experience, alpha(alphaOne)}; }
    /** The solver's rewards (the default config: observed means, no imitation term). */
    learning::Rewards rewards() const { return learning::meanRewards(*experience); }
    /** Play on (FSM mode) until the live level has recorded `observations` more transitions. */
    void observeMore(std::uint64_t observations);
};

/** "paper-G5" or "ego". */
std::string generatedName(ModelKey key);
/** Generated once per key per process (the first call pays the training ticks). */
Generated& generated(ModelKey key);

/** The dense reference: one |S| x |S| matrix per action, straight from the Laplace formula. */
struct DenseModel {
    std::vector<Eigen::MatrixXd> T;
    std::size_t bytes() const;
};
DenseModel denseModel(const learning::LaplaceModel& model);

struct DenseSolution {
    Eigen::VectorXd V;
    learning::StateActionMatrix Q;
    std::size_t sweeps = 0;
};
/** The paper's Figure 1 with dense products: V_0 = 0, Jacobi, stop at max-norm <= epsilon. */
DenseSolution
denseSolve(const DenseModel& dense, const learning::Rewards& R, double gamma, double epsilon);

/** The registration functions of each benchmark file, called by main in this order. */
void registerSolveBenchmarks();
void registerRecordBenchmarks();
void registerTickBenchmarks();
void registerLatencyBenchmarks();
void registerRenderBenchmarks();
void registerIrlBenchmarks();

} // namespace dodge::bench
