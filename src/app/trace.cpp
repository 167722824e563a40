// --trace: one JSON line per tick, for comparing runs (and replays) line by line.
#include "dodge/app/trace.hpp"

#include "dodge/agent/learning_npc.hpp"

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <iterator>

namespace dodge::app {

namespace {

void fnv(std::uint64_t& h, const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
}

void hashLevel(std::uint64_t& h, const agent::MdpLevel* level) {
    if (level == nullptr || !level->solved()) {
        fnv(h, "-", 1);
        return;
    }
    const agent::SolvedPolicy& s = *level->solved();
    fnv(h, s.values.data(), static_cast<std::size_t>(s.values.size()) * sizeof(double));
    fnv(h, s.policy.data(), s.policy.size() * sizeof(std::size_t));
}

/** What identifies the learner's current policy cheaply: when it is unchanged, so is the hash. */
auto policyKey(const agent::LearningNpc& l) {
    const auto& z = l.zoneLevel().solved();
    const agent::MdpLevel* e = l.egoLevel();
    const bool ego = e != nullptr && e->solved();
    return std::tuple<std::int64_t, std::uint64_t, std::size_t, std::int64_t, std::uint64_t>{
        z ? z->tickAtSolve : -1,
        z ? z->observationsAtSolve : 0,
        z ? z->sweeps : 0,
        ego ? e->solved()->tickAtSolve : -1,
        ego ? e->solved()->observationsAtSolve : 0};
}

} // namespace

std::string policyHash(const agent::LearningNpc& learner) {
    if (!learner.hasPolicy()) {
        return "null";
    }
    std::uint64_t h = 0xcbf29ce484222325ULL;
    hashLevel(h, &learner.zoneLevel());
    hashLevel(h, learner.egoLevel());
    return fmt::format("\"{:016x}\"", h);
}

core::Result<std::unique_ptr<Tracer>> Tracer::open(const std::string& path) {
    std::unique_ptr<Tracer> t(new Tracer());
    t->out_.open(path, std::ios::out | std::ios::trunc);
    if (!t->out_) {
        return core::Status::fail("--trace: cannot write '" + path + "': " + std::strerror(errno));
    }
    return t;
}

void Tracer::add(const core::World& w,
                 const std::array<core::Command, 2>& cmds,
                 const agent::LearningNpc& learner) {
    const auto key = policyKey(learner);
    if (key != key_ || (hash_ == "null") == learner.hasPolicy()) {
        key_ = key;
        hash_ = policyHash(learner);
    }
    line_.clear();
    auto it = std::back_inserter(line_);
    const auto& p = w.chars[0];
    const auto& n = w.chars[1];
    fmt::format_to(it,
                   R"({{"tick":{},"match":{},"player":[{},{}],"npc":[{},{}],"facing":["{}","{}"],)"
                   R"("cooldown":[{},{}],"score":[{},{}],"balls":[)",
                   w.tick,
                   w.match,
                   p.pos.x,
                   p.pos.y,
                   n.pos.x,
                   n.pos.y,
                   core::dirLetter(p.facing),
                   core::dirLetter(n.facing),
                   p.cooldown,
                   n.cooldown,
                   p.score,
                   n.score);
    bool first = true;
    for (const core::Ball& b : w.balls) {
        fmt::format_to(it,
                       R"({}[{},{},{},"{}",{}])",
                       first ? "" : ",",
                       b.id,
                       b.pos.x,
                       b.pos.y,
                       core::dirLetter(b.dir),
                       b.owner);
        first = false;
    }
    fmt::format_to(it,
                   R"(],"cmds":["{}{}","{}{}"],"obs":{},"ticks_observed":{},"policy":{}}})",
                   core::dirLetter(cmds[0].move),
                   core::dirLetter(cmds[0].throwDir),
                   core::dirLetter(cmds[1].move),
                   core::dirLetter(cmds[1].throwDir),
                   learner.observations(),
                   learner.ticksObserved(),
                   hash_);
    line_.push_back('\n');
    out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

} // namespace dodge::app
