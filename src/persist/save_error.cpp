// Rendering of save errors.
#include "dodge/persist/save_error.hpp"

namespace dodge::persist {

std::string defaultHint() {
    return "Start fresh with --new, or pick another file with --save PATH.";
}

std::string SaveError::message() const {
    std::string out = path;
    out += kind == SaveProblem::InUse ? " is " : ": ";
    out += problem;
    out += '.';
    if (!hint.empty()) {
        out += ' ';
        out += hint;
    }
    return out;
}

} // namespace dodge::persist
