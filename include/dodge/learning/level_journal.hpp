/** One level's counts, the journal of their changes, and the rows those changes touched. */
#pragma once

#include "dodge/learning/experience.hpp"
#include "dodge/learning/option_stats.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace dodge::learning {

/**
 * S x A counts that fade in O(1), as Experience does: the true value is stored * scale, a decay
 * multiplies the scale only (the stored values are renormalised when it gets tiny). The game's
 * level and the background worker's copy apply the same operations in the same order, so both
 * read the same bits.
 */
class FadingCounts {
public:
    FadingCounts() = default;
    FadingCounts(Eigen::Index S, Eigen::Index A) : stored_(StateActionMatrix::Zero(S, A)) {}
    void add(Eigen::Index s, Eigen::Index a, double n) { stored_(s, a) += n / scale_; }
    void decay(double factor) {
        scale_ *= factor;
        if (scale_ < 1e-150) {
            stored_ *= scale_;
            scale_ = 1.0;
        }
    }
    void clear() {
        stored_.setZero();
        scale_ = 1.0;
    }
    void assign(const StateActionMatrix& values) {
        stored_ = values;
        scale_ = 1.0;
    }
    /** The true counts (a copy: read at solve and save time, never per tick). */
    StateActionMatrix values() const {
        return scale_ == 1.0 ? stored_ : StateActionMatrix(stored_ * scale_);
    }
    double operator()(Eigen::Index s, Eigen::Index a) const { return stored_(s, a) * scale_; }

private:
    StateActionMatrix stored_;
    double scale_ = 1.0;
};

/** One change to a level's counts: the game's level applies it to its own counts and a
 *  background solver replays it on its copy (LevelCounts::apply, the one code path). */
struct JournalEntry {
    /** OptionReward: reward `value` at tick s1 of an option execution of (s, a); OptionEnd:
     *  that execution lasted s1 ticks (its transition comes as a Transition entry). */
    enum class Kind : std::uint8_t {
        Transition,
        HumanAction,
        Decay,
        Clear,
        OptionReward,
        OptionEnd,
        OptionFeature ///< feature `feature` = `value` at tick s1 of an execution of (s, a)
    };
    Kind kind = Kind::Transition;
    std::uint8_t level = 0;
    std::uint8_t feature = 0;
    std::uint32_t s = 0;
    std::uint32_t a = 0;
    std::uint32_t s1 = 0;
    double value = 0; ///< reward (Transition) or factor (Decay)
};

/** What a level has counted: transitions, the human's actions, option statistics (used only
 *  when the level records options). */
struct LevelCounts {
    LevelCounts(std::size_t S, std::size_t A);
    Experience experience;
    FadingCounts humanActions; ///< O(1) decay (a half-life decays every tick)
    OptionStats options;
    bool hasOptions = false;
    const OptionStats* optionsOrNull() const { return hasOptions ? &options : nullptr; }
    /** Apply one change (the game's level and the worker's copy both go through here; the
     *  option entries only when hasOptions). */
    void apply(const JournalEntry& entry);
};

/**
 * The (s, a) rows of an S x A experience that journal entries changed since the last clear(),
 * each listed once, in the order first changed: a Transition changes its row; a Decay or a Clear
 * changes every row (all(): the list then holds only the transitions' rows). What the model
 * divergence weighs and what the background solver updates its Laplace model by.
 */
class ChangedRows {
public:
    ChangedRows() = default;
    ChangedRows(std::size_t S, std::size_t A) : A_(A), slot_(S * A, -1) {}
    /** Note what `entry` changes; true when it is a Transition whose row was not listed yet. */
    bool note(const JournalEntry& entry);
    /** The listed rows (r = s * A + a). */
    std::span<const std::uint32_t> rows() const { return rows_; }
    std::size_t size() const { return rows_.size(); }
    bool all() const { return all_; }
    /** Changes are counted from here (the buffers keep their capacity). */
    void clear();

private:
    std::size_t A_ = 0;
    std::vector<std::int32_t> slot_; ///< per row: index into rows_, -1 = unchanged
    std::vector<std::uint32_t> rows_;
    bool all_ = false;
};

} // namespace dodge::learning
