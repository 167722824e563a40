/** Acting on a level's last solve, with the fallback to the FSM where it is not confident. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/level_recorder.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/learning/level_solve.hpp"

#include <array>
#include <optional>

namespace dodge::agent {

/**
 * A level's solved policy and how the game acts on it (MdpLevel::act, chooseAction and
 * actionDistribution say what each returns). The configuration and the recorder (whose
 * persistence counts weigh the option level's prior) outlive it.
 */
class LevelPolicy {
public:
    LevelPolicy(const AgentConfig& config,
                RecordRule rule,
                int actions,
                const LevelRecorder& recorder);

    const std::optional<learning::SolvedPolicy>& solved() const { return solved_; }
    void set(learning::SolvedPolicy p) { solved_ = std::move(p); }
    void reset() { solved_.reset(); }

    bool confident(int s) const;
    core::Dir act(int s, bool fallback) const;
    int chooseAction(int s, bool fallback, core::Rng& rng, int previous = -1) const;
    std::array<double, kOptionActions> actionDistribution(int s, int previous = -1) const;

private:
    const AgentConfig* config_;
    RecordRule rule_;
    int actions_;
    const LevelRecorder* recorder_;
    std::optional<learning::SolvedPolicy> solved_;
};

} // namespace dodge::agent
