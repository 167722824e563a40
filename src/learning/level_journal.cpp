// A level's counts, their journal, and the rows it changed.
#include "dodge/learning/level_journal.hpp"

namespace dodge::learning {

LevelCounts::LevelCounts(std::size_t S, std::size_t A)
    : experience(S, A), humanActions(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(A)) {}

void LevelCounts::apply(const JournalEntry& e) {
    OptionStats* const opts = hasOptions ? &options : nullptr;
    switch (e.kind) {
    case JournalEntry::Kind::OptionReward:
        if (opts != nullptr) {
            opts->addRewardAt(e.s, e.a, e.s1, e.value);
        }
        break;
    case JournalEntry::Kind::OptionEnd:
        if (opts != nullptr) {
            opts->addExecutions(e.s, e.a, e.s1, e.value);
        }
        break;
    case JournalEntry::Kind::OptionFeature:
        if (opts != nullptr && e.feature < opts->featureCount()) {
            opts->addFeatureAt(e.s, e.a, e.s1, e.feature, e.value);
        }
        break;
    case JournalEntry::Kind::Transition:
        experience.record(e.s, e.a, e.s1, e.value);
        break;
    case JournalEntry::Kind::HumanAction:
        humanActions.add(static_cast<Eigen::Index>(e.s), static_cast<Eigen::Index>(e.a), e.value);
        break;
    case JournalEntry::Kind::Decay:
        experience.decay(e.value);
        humanActions.decay(e.value);
        if (opts != nullptr) {
            opts->decay(e.value);
        }
        break;
    case JournalEntry::Kind::Clear:
        experience.clear();
        humanActions.clear();
        if (opts != nullptr) {
            opts->clear();
        }
        break;
    }
}

bool ChangedRows::note(const JournalEntry& e) {
    if (e.kind == JournalEntry::Kind::Decay || e.kind == JournalEntry::Kind::Clear) {
        all_ = true;
        return false;
    }
    if (e.kind != JournalEntry::Kind::Transition) {
        return false;
    }
    const std::size_t row = static_cast<std::size_t>(e.s) * A_ + e.a;
    if (slot_[row] >= 0) {
        return false;
    }
    slot_[row] = static_cast<std::int32_t>(rows_.size());
    rows_.push_back(static_cast<std::uint32_t>(row));
    return true;
}

void ChangedRows::clear() {
    for (const std::uint32_t r : rows_) {
        slot_[r] = -1;
    }
    rows_.clear();
    all_ = false;
}

} // namespace dodge::learning
