/** --trace FILE: one JSON line per tick (positions, score, the learner's counts, a policy hash). */
#pragma once

#include "dodge/core/result.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <tuple>

namespace dodge::agent {
class LearningNpc;
}

namespace dodge::app {

/**
 * Written after each tick, once the tick's learning (and any policy installed) is done, so two
 * runs that shaped the learner the same way write the same lines. A line:
 * {"tick":12,"match":1,"player":[3,7],"npc":[20,7],"facing":["e","w"],"cooldown":[0,5],
 *  "score":[1,0],"balls":[[4,9,7,"e",0]],"cmds":["n.","we"],"obs":240,"ticks_observed":12,
 *  "policy":"9f2c..."}  (policy: null until one exists; an FNV-1a hash of both levels' V).
 */
class Tracer {
public:
    /** Opens `path` for writing, or why it cannot ("--trace: cannot write 'PATH': ..."). */
    static core::Result<std::unique_ptr<Tracer>> open(const std::string& path);
    void add(const core::World& after,
             const std::array<core::Command, 2>& cmds,
             const agent::LearningNpc& learner);
    bool good() const { return out_.good(); }
    void flush() { out_.flush(); }

private:
    Tracer() = default;
    std::ofstream out_;
    std::string line_;
    std::tuple<std::int64_t, std::uint64_t, std::size_t, std::int64_t, std::uint64_t> key_{
        -1, 0, 0, -1, 0};
    std::string hash_ = "null";
};

/** FNV-1a over both levels' solved values and policies: "null" without a policy. */
std::string policyHash(const agent::LearningNpc& learner);

} // namespace dodge::app
