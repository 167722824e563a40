/** ScriptController: drives the player or the NPC from a parsed Script, one tick per decide(). */
#pragma once

#include "dodge/control/controller.hpp"
#include "dodge/control/script.hpp"

#include <cstdint>
#include <memory>

namespace dodge::control {

/**
 * Plays one side of a Script: the player column when decide() is asked for core::kPlayer, the
 * NPC column for core::kNpc. Each decide() call consumes one scripted tick, so call it exactly
 * once per engine step (the same calls a recording made). After the last tick it stands still
 * (and finished() is true). A `t` throw is resolved here, against the character's facing in the
 * world it is given (see ScriptCommand::resolve). For kNpc on a script without an NPC column it
 * also stands: check drivesNpc() and let the NPC's own controller decide instead. The script is
 * shared, so one controller per side can walk the same parsed text.
 */
class ScriptController final : public Controller {
public:
    explicit ScriptController(std::shared_ptr<const Script> script);
    explicit ScriptController(Script script)
        : ScriptController(std::make_shared<const Script>(std::move(script))) {}

    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "script"; }
    /** No-op: a script runs on across matches (a recording spans all of them). */
    void reset() override {}

    /** Every scripted tick has been consumed. */
    bool finished() const { return run_ >= script_->runs().size(); }
    /** The script has an NPC column (a replay or a recording). */
    bool drivesNpc() const { return script_->hasNpc(); }
    /** decide() calls so far. */
    std::int64_t ticksDone() const { return ticksDone_; }
    /** Source line of the tick the last decide() played; 0 before the first or after the end. */
    int line() const { return line_; }
    const Script& script() const { return *script_; }

private:
    std::shared_ptr<const Script> script_;
    std::size_t run_ = 0;
    std::int64_t offset_ = 0;
    std::int64_t ticksDone_ = 0;
    int line_ = 0;
};

} // namespace dodge::control
