/** `dodgeball experiment`: headless train-then-evaluate runs over conditions, demonstrators,
 *  state encoders and seeds, with the metrics, CSV files, a table and an SVG plot. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/metrics.hpp"
#include "dodge/app/options.hpp"
#include "dodge/core/world.hpp"

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dodge::app {

/** Who drives the NPC during evaluation. */
struct Condition {
    enum class Kind { Random, Fsm, Mdp, MdpFsm, Hybrid, Untrained };
    Kind kind = Kind::Mdp;
    double share = 0.9; ///< hybrid: share of ticks the MDP steers
    std::string
        name; ///< as written in the output: random, fsm, mdp, mdp-fsm, hybrid, hybrid:P, ...
    friend bool operator==(const Condition&, const Condition&) = default;
};

/**
 * "random", "fsm", "mdp", "mdp-fsm", "hybrid" (share = defaultShare), "hybrid:P" (0 <= P <= 1),
 * "untrained" (mdp mode with a policy solved from zero observations). nullopt if unknown.
 */
std::optional<Condition> parseCondition(std::string_view s, double defaultShare);
/** The default list: random, fsm, mdp, mdp-fsm, hybrid, untrained. */
std::vector<std::string> defaultConditionNames();

struct ExperimentOptions {
    core::GameConfig game;    ///< rules; game.seed is the base seed every run seed derives from
    agent::AgentConfig agent; ///< the learner (agent.state is set per run from `states`)
    std::vector<agent::StateKind> states{agent::StateKind::Paper, agent::StateKind::Ego};
    std::vector<Condition> conditions;
    std::vector<std::string> demonstrators; ///< names, as shown in tables
    /** Per demonstrator, what makePlayer() gets: the name, or a cmd: spec (empty: the name). */
    std::vector<std::string> demonstratorSpecs;
    /** A built-in demonstrator every condition is evaluated against instead of the one it
     *  trained with (empty: the same): e.g. `random`, an opponent that does not chase, to see
     *  the distance the NPC itself keeps. */
    std::string evalAgainst;
    double botTimeout = 1.0;                  ///< cmd: bots: seconds per exchange
    std::string botLog = "dodgeball-bot.log"; ///< cmd: bots: their stderr
    int seeds = 10;
    std::int64_t trainTicks = experimentRunDefault("train-ticks"); ///< app::kRunSettings
    std::int64_t evalTicks = experimentRunDefault("eval-ticks");
    int jobs = 1;
};

/** The game seed of run seed i (1-based): the arena layout and the world's own randomness. */
std::uint64_t gameSeedFor(std::uint64_t base, int seed);
/**
 * The seed of one (seed, demonstrator) unit: every controller's seed derives from it, so a run
 * depends on neither the order of the lists nor the number of jobs. The state encoder does not
 * enter it, so paper and ego runs see the same training play (the FSM drives) and the same
 * evaluation opponent: paired comparisons.
 */
std::uint64_t unitSeed(std::uint64_t gameSeed, std::string_view demonstrator);

/** Index of one run in the option lists. */
struct RunKey {
    std::size_t state = 0;
    std::size_t condition = 0;
    std::size_t demonstrator = 0;
    int seed = 1;
};

/** What the learner an NPC uses cost to build (deterministic; wall-clock is in TimingRow). */
struct TrainingCost {
    std::uint64_t observations = 0; ///< transitions recorded, all levels
    std::size_t zonePairs = 0;      ///< distinct (s, a) seen by the zone level
    std::size_t egoPairs = 0;       ///< the same for the egocentric level (0 for paper)
    std::size_t zoneSweeps = 0;     ///< value-iteration sweeps of the last solve
    std::size_t egoSweeps = 0;
};

struct RunResult {
    RunKey key;
    std::uint64_t gameSeed = 0;
    agent::metrics::Summary npc;  ///< the NPC's metrics against the demonstrator
    agent::metrics::Summary demo; ///< the demonstrator's own (movement references)
    /** Share of the learned-move decisions the policy took (the rest fell back to the FSM);
     *  undefined where no learned move is decided per tick (random, fsm, mdp-fsm). */
    double policyShare = agent::metrics::kUndefined;
    /** Mean Manhattan distance between the demonstrator and the FSM over the training ticks (the
     *  distance the demonstrator keeps; the same for every condition of a unit). */
    double trainDistance = agent::metrics::kUndefined;
    TrainingCost cost;
};

/** Wall-clock of one phase of one (state, demonstrator, seed) unit. Never in results.csv. */
struct TimingRow {
    std::size_t state = 0;
    std::size_t demonstrator = 0;
    int seed = 1;
    std::string phase; ///< train, solve-zone, solve-ego, eval:<condition>
    double ms = 0;
};

struct ExperimentResults {
    std::vector<RunResult> runs; ///< ordered by (state, condition, demonstrator, seed) list order
    std::vector<TimingRow> timings;
    double wallMs = 0;
    int jobs = 1;
};

/** Run everything on `jobs` threads. Results are identical whatever the number of jobs. */
ExperimentResults runExperiment(const ExperimentOptions& o);

/** One numeric column of results.csv (and, when `summarized`, of summary.csv). */
struct MetricColumn {
    const char* name;
    bool integer;    ///< printed without decimals
    bool summarized; ///< gets a mean and CI in summary.csv
    double (*get)(const RunResult&);
};
const std::vector<MetricColumn>& metricColumns();

std::string resultsCsv(const ExperimentOptions& o, const ExperimentResults& r);
std::string summaryCsv(const ExperimentOptions& o, const ExperimentResults& r);
std::string timingsCsv(const ExperimentOptions& o, const ExperimentResults& r);
/** The stdout table: mean +- CI half-width over seeds per state x condition x demonstrator. */
std::string resultTable(const ExperimentOptions& o, const ExperimentResults& r);
/** Hit rate and stuck index per condition and state encoder, one panel per demonstrator. */
std::string plotSvg(const ExperimentOptions& o, const ExperimentResults& r);

/** The values of one summarized column for one (state, condition, demonstrator), over seeds. */
std::vector<double> columnValues(const ExperimentResults& r,
                                 const MetricColumn& c,
                                 std::size_t state,
                                 std::size_t condition,
                                 std::size_t demonstrator);

/** Run and write DIR/{results,summary,timings}.csv and DIR/plot.svg; table to `out`.
 *  Returns the exit code (2 on a file error). */
int runExperimentCommand(const ExperimentOptions& o,
                         const std::string& outDir,
                         bool quiet,
                         std::ostream& out,
                         std::ostream& err);

} // namespace dodge::app
