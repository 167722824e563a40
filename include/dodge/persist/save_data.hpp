/** SaveData: everything a save holds, as plain values; taken from and given to a LearningNpc. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/core/world.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dodge::persist {

/** Which MdpLevel of the LearningNpc a level is (the zone level always comes first). */
enum class LevelKind : std::uint8_t { Zone = 0, Ego = 1 };

/** One stored successor of a pair: N(s, a, s1), the true (unscaled, decayed) count. */
struct SavedSuccessor {
    std::uint32_t s1 = 0;
    double n = 0.0; ///< finite, >= 0
    friend bool operator==(const SavedSuccessor&, const SavedSuccessor&) = default;
};

/** One visited (s, a), row = s * A + a, with its successors in the experience's own order. */
struct SavedPair {
    std::uint32_t row = 0;
    double rewardSum = 0.0;                 ///< finite; true value
    std::vector<SavedSuccessor> successors; ///< non-empty, distinct s1
    friend bool operator==(const SavedPair&, const SavedPair&) = default;
};

/** A nonzero entry of a sparse S x A matrix (human actions, visits at solve). */
struct SavedEntry {
    std::uint32_t row = 0; ///< s * A + a
    double value = 0.0;    ///< finite, > 0
    friend bool operator==(const SavedEntry&, const SavedEntry&) = default;
};

/**
 * agent::SolvedPolicy as stored. Q is kept rather than recomputed: the solver's Q is the last
 * Jacobi sweep's, built on V_{t-1}, so a Bellman backup of the stored V would differ in the last
 * bits, and the fallback rule compares Q entries. `bound` is not stored (it follows from gamma and
 * epsilon, and is +inf at gamma = 1).
 */
struct SavedPolicy {
    std::vector<double> values;       ///< S, finite
    std::vector<std::uint8_t> policy; ///< S, each < A
    std::vector<double> q;            ///< S * A row-major, finite
    std::vector<SavedEntry> visits;   ///< visits(s, a) when solved, nonzeros only
    std::uint64_t sweeps = 0;
    double residual = 0.0; ///< finite, >= 0
    bool converged = false;
    double solveMs = 0.0; ///< finite, >= 0
    std::uint64_t observationsAtSolve = 0;
    std::int64_t tickAtSolve = 0;
    /** The acting solver's spec (1.2+; all empty for the paper's solver): nonzeros of the
     *  allowed mask, the prior and the follow distribution. A state decides when it has an
     *  allowed action. */
    bool acting = false;
    double valueLoss = 0.0; ///< the spec's per-decision budget (finite, >= 0)
    std::vector<SavedEntry> allowed;
    std::vector<SavedEntry> prior;
    std::vector<SavedEntry> follow;
    /** The learned reward the policy was solved with (1.6+; agent::LearnedReward): K learned
     *  and K hand-set weights, all empty for the hand-set reward. */
    std::vector<double> rewardWeights;
    std::vector<double> rewardHandSet;
    double rewardLogLikelihood = 0.0; ///< finite, <= 0
    double rewardObservations = 0.0;  ///< finite, >= 0
    std::uint32_t rewardIterations = 0;
    std::uint32_t rewardEvaluations = 0;
    bool rewardConverged = false;
    friend bool operator==(const SavedPolicy&, const SavedPolicy&) = default;
};

/** One MdpLevel: the frequency matrix, reward sums, human actions and the last policy. */
struct SavedLevel {
    LevelKind kind = LevelKind::Zone;
    std::uint32_t states = 0;
    std::uint32_t actions = 0;
    std::uint64_t records = 0;     ///< Experience::recordCount()
    std::vector<SavedPair> pairs;  ///< rows strictly increasing
    std::vector<SavedEntry> human; ///< rows strictly increasing (format 1.1+)
    /** Option zone level (1.2+): nonzero executions(s, o, k) at cell (s*A + o)*H + k-1 and
     *  rewardAt(s, o, t) at (s*A + o)*H + t, H = AgentConfig::holdTicks. */
    std::vector<SavedEntry> optionExecutions;
    std::vector<SavedEntry> optionRewards; ///< values may be negative (finite, nonzero)
    /** The option zone level's reward features (1.6+, a learned reward only): row =
     *  ((s * A + o) * H + t) * K + k, featureAt(s, o, t, k), nonzeros only. */
    std::vector<SavedEntry> optionFeatures;
    std::optional<SavedPolicy> solved;

    std::size_t nonZeros() const;
    friend bool operator==(const SavedLevel&, const SavedLevel&) = default;
};

/** Metadata. Times are UTC seconds since 1970, from the caller's clock. */
struct SaveMeta {
    std::uint16_t major = 0; ///< format version the data was read from (set by the decoder)
    std::uint16_t minor = 0;
    std::string program;      ///< dodge::kVersion of the writer, e.g. "0.1.0"
    std::int64_t created = 0; ///< when this line of saves started (kept across writes)
    std::int64_t updated = 0; ///< when this file was written
    std::int64_t ticksObserved = 0;
    std::int64_t sessionTick = 0; ///< the game tick of the writing session at the write
    /** Set by the decoder when an older format was upgraded (e.g. "the zone level is re-learned
     *  as options; the ego level's 12345 observations are kept"); empty otherwise. */
    std::string upgraded;
    friend bool operator==(const SaveMeta&, const SaveMeta&) = default;
};

/** The whole save. levels.size() == 2 exactly when agent.state == Ego. */
struct SaveData {
    SaveMeta meta;
    core::GameConfig game; ///< the arena (width, height, obstacles, seed) and the rules, for info
    agent::AgentConfig agent;
    std::vector<SavedLevel> levels;
    /** The player's calm style (1.5+): nonzero CalmStyle::counts() entries, rows < kSize. */
    std::vector<SavedEntry> style;
    /** The zone level's option persistence counts (1.5+): seen[4], expected[4]. */
    std::array<double, 2 * agent::MdpLevel::kRelations> persistence{};

    /** Observations over all levels (LearningNpc::observations()). */
    std::uint64_t observations() const;
};

/**
 * Which rule stopped the saved solve. The save does not store it (its format predates the rule);
 * it follows from what it does store. The acting solver stops on the max norm (`acting`). Of the
 * others, the paper's value iteration keeps its last sweep's V_t(s) = max_a Q(s, a), bit for bit,
 * while solvePolicy (the span rule) keeps Q = bellmanQ(V_t), whose row maxima are the next
 * sweep's V_{t+1}: they equal V_t only at an exact fixed point, where V_t = V* and the max-norm
 * reading holds too.
 */
learning::StopRule savedStopRule(const SavedPolicy& p);

/** Every field of two AgentConfigs equal (AgentConfig's own == is deleted: Params has none). */
bool sameAgentConfig(const agent::AgentConfig& a, const agent::AgentConfig& b);

/** The states a level has under a configuration: 2 G^4 for the zone level, 1184 or 14208 for ego.
 */
std::uint64_t expectedStates(LevelKind kind, const agent::AgentConfig& config);
/** The ego level's states before format 1.3 (no poised-opponent values): 800 or 9600. */
std::uint64_t legacyEgoStates(const agent::AgentConfig& config);

/**
 * Everything learned by `npc`, in O(nnz + S * A). `meta.program` is filled with dodge::kVersion
 * and `meta.ticksObserved` from the npc; the caller sets the times and sessionTick.
 */
SaveData capture(const agent::LearningNpc& npc, const core::GameConfig& game);

/**
 * A new LearningNpc with the save's AgentConfig on `arena`, seeded with `seed`, holding the saved
 * counts, reward sums, human actions, policy and ticks observed. Precondition: `data` came from
 * decode() (indices in range) and `arena` is the save's arena. After this the NPC decides exactly
 * as the saved one did, given the same random state.
 */
std::unique_ptr<agent::LearningNpc>
restore(const SaveData& data, const core::Arena& arena, std::uint64_t seed);

} // namespace dodge::persist
