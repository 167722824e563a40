// exportMdp(): a save's level through MdpLevel::solverRewards() into the dodgeball-mdp writer.
#include "dodge/persist/save_export.hpp"

#include "dodge/agent/reward_features.hpp"
#include "dodge/learning/mdp_file.hpp"
#include "dodge/version.hpp"

#include <ostream>

namespace dodge::persist {

const SavedLevel* findLevel(const SaveData& data, LevelKind kind) {
    for (const SavedLevel& l : data.levels) {
        if (l.kind == kind) {
            return &l;
        }
    }
    return nullptr;
}

bool exportMdp(const SaveData& data, LevelKind kind, std::ostream& out) {
    // The NPC's own MdpLevel computes the rewards, so the export cannot drift from the game.
    const auto npc = restore(data, core::makeWorld(data.game).arena, data.game.seed);
    const agent::MdpLevel* level = kind == LevelKind::Zone ? &npc->zoneLevel() : npc->egoLevel();
    if (level == nullptr) {
        return false;
    }
    const agent::AgentConfig& c = npc->config();
    out << "# exported by dodgeball " << kVersion << ": "
        << (kind == LevelKind::Zone ? "zone" : "ego") << " level, state "
        << agent::stateKindName(c.state) << ", zones " << c.zones << ", imitation "
        << c.imitationWeight() << "\n";
    const SavedLevel* saved = findLevel(data, kind);
    if (saved != nullptr && saved->solved) {
        out << "# policy solved at tick " << saved->solved->tickAtSolve << " from "
            << saved->solved->observationsAtSolve << " observations; " << saved->records
            << " observations now\n";
    }
    if (c.actingSolver()) {
        out << "# the game solves this level with its acting solver ("
            << (level->recordRule() == agent::RecordRule::Option
                    ? "a semi-MDP over options, rewards are per-tick means here, "
                    : "")
            << agent::policyKindName(c.policyKind())
            << " policy, backups over the acting set): 'mdp solve' of this file solves the "
               "plain MDP over the same counts, so its policy can differ\n";
    }
    if (c.symmetryPrior > 0 && !level->shape().turned.empty()) {
        out << "# the game also pools a rotation prior into these counts when it solves "
               "(--symmetry-prior "
            << c.symmetryPrior << "): this file holds the counts alone\n";
    }
    if (saved != nullptr && saved->solved && !saved->solved->rewardWeights.empty()) {
        const SavedPolicy& p = *saved->solved;
        out << "# the game solved this level with a reward learned from the player (--reward "
               "learned, from "
            << p.rewardObservations << " of the player's options, log-likelihood "
            << p.rewardLogLikelihood << "); the rewards below are the hand-set ones. Learned "
            << "weight (hand-set):";
        for (std::size_t k = 0; k < p.rewardWeights.size(); ++k) {
            out << (k == 0 ? " " : ", ") << agent::rewardFeatureName(static_cast<int>(k)) << ' '
                << p.rewardWeights[k] << " (" << p.rewardHandSet[k] << ")";
        }
        out << "\n";
    }
    learning::writeMdp(out,
                       static_cast<std::size_t>(level->numStates()),
                       static_cast<std::size_t>(level->numActions()),
                       c.gamma,
                       level->alpha(),
                       c.epsilon,
                       level->experience(),
                       level->solverRewards());
    return static_cast<bool>(out);
}

} // namespace dodge::persist
