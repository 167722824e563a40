/** --record: writes the session's per-tick commands (both sides) as a replayable script. */
#pragma once

#include "dodge/control/script.hpp"
#include "dodge/core/result.hpp"
#include "dodge/core/world.hpp"

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace dodge::app {

/** Streams every tick to FILE as it happens, so a crash loses at most the pending run. */
class Recorder {
public:
    /** Opens `path` for writing, or why it cannot ("--record: cannot write 'PATH': ..."). */
    static core::Result<std::unique_ptr<Recorder>>
    open(const std::string& path, const core::GameConfig& config, std::optional<double> tps);
    void add(core::Command player, core::Command npc) { writer_->add(player, npc); }
    /** A replay line (`#% TEXT`, a comment to the script parser, see replay.hpp) after the ticks
     *  added so far. */
    void event(std::string_view text) {
        writer_->finish();
        out_ << "#% " << text << '\n';
    }
    /** Ticks added so far. */
    std::int64_t ticks() const { return writer_->ticks(); }
    /** Write the pending run and flush; fails ("--record: writing 'PATH' failed") when anything
     *  written so far failed (a full disk, an I/O error): the recording is then incomplete. */
    core::Status finish();
    bool good() const { return out_.good(); }

private:
    Recorder() = default;
    std::string path_;
    std::ofstream out_;
    std::unique_ptr<control::ScriptWriter> writer_;
};

} // namespace dodge::app
