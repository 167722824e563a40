/** Helpers for the save tests: a trained NPC, a scratch folder, file bytes, decisions of play. */
#pragma once

#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

namespace dodge::test {

/** A fresh folder under the temp dir, removed (with everything in it) on destruction. */
class ScratchDir {
public:
    explicit ScratchDir(const std::string& name)
        : path_(std::filesystem::temp_directory_path() /
                ("dodge_persist_" + name + "_" + std::to_string(::getpid()))) {
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::string path() const { return path_.string(); }
    /** Names of the files in the folder, sorted. */
    std::vector<std::string> list() const {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(path_)) {
            names.push_back(e.path().filename().string());
        }
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    std::filesystem::path path_;
};

inline std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/** The small arena most save tests use: 12 x 8, two obstacle blocks. */
inline core::GameConfig smallGame(std::uint64_t seed = 3) {
    core::GameConfig g;
    g.width = 12;
    g.height = 8;
    g.obstacles = 2;
    g.seed = seed;
    return g;
}

/** An NPC that watched `ticks` ticks of the sidestepper (FSM mode), then solved its policy. */
inline std::unique_ptr<agent::LearningNpc> trainNpc(const core::GameConfig& game,
                                                    const agent::AgentConfig& config,
                                                    std::int64_t ticks,
                                                    bool solve = true) {
    core::World world = core::makeWorld(game);
    auto npc = std::make_unique<agent::LearningNpc>(config, world.arena, game.seed);
    npc->setMode(agent::Mode::Fsm);
    auto player = control::makeDemonstrator("sidestepper", core::deriveSeed(game.seed, 7));
    agent::play(world, *player, *npc, npc.get(), ticks);
    if (solve) {
        npc->computePolicy(world.tick);
    }
    npc->setMode(agent::Mode::Mdp);
    return npc;
}

/**
 * The NPC's commands over `ticks` ticks against a fresh sidestepper from a fresh world, learning
 * as it goes; the policy is re-solved after `resolveAt` ticks (< 0: never).
 */
inline std::vector<core::Command> decisions(agent::LearningNpc& npc,
                                            const core::GameConfig& game,
                                            std::int64_t ticks,
                                            std::int64_t resolveAt = -1) {
    core::World world = core::makeWorld(game);
    auto player = control::makeDemonstrator("sidestepper", core::deriveSeed(game.seed, 99));
    std::vector<core::Command> out;
    const agent::TickObserver record = [&out](const core::World&,
                                              const std::array<core::Command, 2>& cmds,
                                              const core::TickEvents&) { out.push_back(cmds[1]); };
    if (resolveAt >= 0) {
        agent::play(world, *player, npc, &npc, resolveAt, record);
        npc.computePolicy(world.tick);
        agent::play(world, *player, npc, &npc, ticks - resolveAt, record);
    } else {
        agent::play(world, *player, npc, &npc, ticks, record);
    }
    return out;
}

/** A save of `npc` with fixed times, ready to encode. */
inline persist::SaveData snapshotOf(const agent::LearningNpc& npc, const core::GameConfig& game) {
    persist::SaveData d = persist::capture(npc, game);
    d.meta.created = 1700000000;
    d.meta.updated = 1700003600;
    d.meta.sessionTick = 42;
    return d;
}

} // namespace dodge::test
