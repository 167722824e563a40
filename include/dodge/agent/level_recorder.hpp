/** A level's record rules: what one tick of play adds to its counts, as journal entries. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/encoding_cache.hpp"
#include "dodge/agent/reward_features.hpp"
#include "dodge/agent/state_encoder.hpp"
#include "dodge/core/world.hpp"
#include "dodge/learning/level_journal.hpp"
#include "dodge/learning/level_solve.hpp"

#include <array>
#include <cstdint>

namespace dodge::agent {

inline constexpr int kActions = 4;       ///< N, E, S, W
inline constexpr int kOptionActions = 5; ///< option zone level: go N, E, S, W; hold (or takeover)
inline constexpr int kHold = 4;          ///< the hold option (the takeover in threatened states)
inline constexpr int kMaxHoldTicks = 64; ///< upper bound of AgentConfig::holdTicks

/**
 * Turns both sides' trajectories into a level's observations by its RecordRule (Tick, Change
 * or Option segments), and counts the player's persistence at the option level. Every change
 * to the counts leaves as a journal entry through a Sink (the level applies it to its counts
 * and mirrors it to a background solver); the recorder keeps only its open segments and the
 * persistence counts. Two observation streams (side 0 = the player seen as self, role-swapped;
 * side 1 = the NPC itself) feed one frequency matrix. Never allocates per tick.
 */
class LevelRecorder {
public:
    /** Where the entries go; counts() are the level's counts as applied so far (the option
     *  level records the reward features when its option statistics have them). */
    class Sink {
    public:
        virtual void apply(const learning::JournalEntry& entry) = 0;
        virtual const learning::LevelCounts& counts() const = 0;

    protected:
        ~Sink() = default;
    };

    /** The encoder, configuration and shape outlive the recorder. */
    LevelRecorder(const StateEncoder& encoder,
                  RecordRule rule,
                  const AgentConfig& config,
                  const learning::LevelShape& shape);

    /** The reward weights this level records with: the configuration's, the throwing-chance
     *  bonus only at the option zone level. */
    RewardWeights levelRewards() const;
    /** After core::step: record each observed side's tick from the cache's state before; the
     *  states encoded after go to the cache. */
    void endTick(const core::World& world,
                 const std::array<core::Dir, 2>& moves,
                 const std::array<bool, 2>& observeSide,
                 EncodingCache& cache,
                 Sink& sink);
    /** Forget open segments (a new match starts: no transition spans the restart). */
    void breakSegments();
    /** Forget the segments and the persistence counts. */
    void clear();
    /** Fade the persistence counts with the level's counts. */
    void decay(double factor);

    /** How the next option relates to a go-d just ended: the same way, back, a turn, a hold. */
    enum Relation : std::uint8_t { Same, Back, Turn, Stop, kRelations };
    static Relation relation(int previous, int option);
    /** (seen + 1) / (expected + 1) for relation rel (MdpLevel::persistence). */
    double persistence(Relation rel) const;
    const std::array<double, 2 * kRelations>& persistenceCounts() const { return persist_; }
    /** Replace them (a loader): false, and nothing changed, when a count is negative or not
     *  finite. */
    bool setPersistenceCounts(const std::array<double, 2 * kRelations>& counts);

private:
    struct Segment {
        int start = -1; ///< state at the start of the open segment, -1 = none
        int action = -1;
        double rewardSum = 0; ///< non-hit reward summed over the segment's ticks
        double hitReward = 0; ///< hit penalties, counted in full
        int ticks = 0;
    };
    /** An option execution being cut from one side's trajectory. */
    struct OptionSegment {
        int start = -1; ///< state where it started, -1 = none
        int zone = -1;  ///< self's zone there
        bool takeover = false;
        int lastMove = -1;
        int ticks = 0;
        std::array<double, kMaxHoldTicks> rewards{};
        /** Per tick, the reward features (kRewardFeatures each) when the level records them. */
        std::array<double, static_cast<std::size_t>(kMaxHoldTicks) * kRewardFeatures> features{};
    };

    void optionTick(
        int side, int s0, int s1, double r, core::Dir move, const core::World& world, Sink& sink);
    void option(int side, int s, int o, int s1, const OptionSegment& seg, Sink& sink);

    const StateEncoder* encoder_;
    RecordRule rule_;
    const AgentConfig* config_;
    const learning::LevelShape* shape_;
    std::array<Segment, 2> segments_{};
    std::array<OptionSegment, 2> optionSegments_{};
    std::array<double, 2 * kRelations> persist_{}; ///< seen[4], expected[4]
    int playerLastGo_ = -1; ///< the player's last calm go option (-1: none, a hold, a takeover)
};

} // namespace dodge::agent
