// --record: a script writer on a file.
#include "dodge/app/recorder.hpp"

#include "dodge/version.hpp"

#include <cerrno>
#include <cstring>

namespace dodge::app {

core::Result<std::unique_ptr<Recorder>>
Recorder::open(const std::string& path, const core::GameConfig& config, std::optional<double> tps) {
    std::unique_ptr<Recorder> r(new Recorder());
    r->path_ = path;
    r->out_.open(path, std::ios::out | std::ios::trunc);
    if (!r->out_) {
        return core::Status::fail("--record: cannot write '" + path + "': " + std::strerror(errno));
    }
    r->writer_ = std::make_unique<control::ScriptWriter>(r->out_);
    control::ScriptDirectives d = control::directivesFromConfig(config);
    d.tps = tps;
    r->writer_->header(d, std::string("recorded by dodgeball ") + kVersion);
    return r;
}

core::Status Recorder::finish() {
    writer_->finish();
    if (!out_.good()) {
        return core::Status::fail("--record: writing '" + path_ + "' failed");
    }
    return {};
}

} // namespace dodge::app
