// Session: world + keyboard player + NPC, ticked by the interactive loop.
#include "dodge/app/session.hpp"

#include "dodge/agent/learning_npc.hpp"
#include "dodge/control/simple_controllers.hpp"

namespace dodge::app {

namespace {
// Placeholder NPC brain until the learning agent is wired in.
control::RandomController& fallbackNpc(std::uint64_t seed) {
    static control::RandomController npc(seed);
    return npc;
}
} // namespace

Session::Session(Options options) : options_(options), world_(core::makeWorld(options.game)) {}
Session::~Session() = default;

core::TickEvents Session::tick() {
    std::array<core::Command, 2> cmds{keyboard_.decide(world_, core::kPlayer),
                                      fallbackNpc(options_.game.seed).decide(world_, core::kNpc)};
    return core::step(world_, cmds);
}

void Session::startNextMatch() { core::startNextMatch(world_); }
std::string Session::modeName() const { return "random"; }
std::vector<std::string> Session::statusItems() const { return {}; }
std::optional<std::string> Session::handleKey(int) { return std::nullopt; }
std::vector<KeyHelp> Session::keyHelp() const { return {}; }
bool Session::unsavedLearning() const { return false; }

} // namespace dodge::app
