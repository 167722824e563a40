// ScriptController: walks a Script's runs in O(1) per tick and resolves facing throws.
#include "dodge/control/script_controller.hpp"

namespace dodge::control {

ScriptController::ScriptController(std::shared_ptr<const Script> script)
    : script_(std::move(script)) {
    if (!script_) {
        script_ = std::make_shared<const Script>();
    }
}

core::Command ScriptController::decide(const core::World& world, int self) {
    ++ticksDone_;
    const auto& runs = script_->runs();
    if (run_ >= runs.size()) {
        line_ = 0;
        return {};
    }
    const ScriptRun& r = runs[run_];
    line_ = r.line;
    if (++offset_ >= r.count) {
        ++run_;
        offset_ = 0;
    }
    if (self == core::kNpc && !script_->hasNpc()) {
        return {};
    }
    const ScriptCommand& c = self == core::kNpc ? r.npc : r.player;
    return c.resolve(world.chars[static_cast<std::size_t>(self)].facing);
}

} // namespace dodge::control
