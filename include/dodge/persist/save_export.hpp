/** A save's learned model as a `dodgeball-mdp 1` file, the input of `dodgeball mdp solve`. */
#pragma once

#include "dodge/persist/save_data.hpp"

#include <iosfwd>
#include <optional>
#include <string>

namespace dodge::persist {

/**
 * Write level `kind` of `data` (precondition: it has that level) as a model file: a comment
 * header, then learning::writeMdp with the level's counts, MdpLevel::solverRewards() (observed
 * means plus the imitation term), gamma, epsilon and the resolved alpha (auto = 1 / |S|), all as
 * shortest round-trip numbers. `mdp solve` on it runs the same value iteration on the same
 * numbers as the game's last solve, so it gives the stored policy exactly when no observation came
 * after that solve. Returns false when the stream failed.
 */
bool exportMdp(const SaveData& data, LevelKind kind, std::ostream& out);

/** The level of `data` of that kind, or nullptr. */
const SavedLevel* findLevel(const SaveData& data, LevelKind kind);

} // namespace dodge::persist
