/** A save that could not be read, matched, locked or written: what, where, and the way out. */
#pragma once

#include <string>

namespace dodge::persist {

/** What went wrong, for callers that branch (tests, the CLI's exit code is 2 for every kind). */
enum class SaveProblem {
    Missing,     ///< no file at the path (and no backup): `save info` and `mdp export` only
    Io,          ///< the OS refused to read, write, rename or lock (the message carries errno)
    Empty,       ///< zero bytes
    NotASave,    ///< wrong magic
    Truncated,   ///< shorter than its header says
    Corrupt,     ///< bad checksum, trailing bytes, an index or number out of range
    TooNew,      ///< a newer format major or minor than this program reads
    Unsupported, ///< an older major this program cannot read
    Mismatch,    ///< a good save, made for another arena or state design than requested
    InUse,       ///< another dodgeball holds the lock
    TooLarge,    ///< loading it would exceed the memory budget (core::budget(), --max-memory)
};

/**
 * A typed error, rendered by message() as "PATH: PROBLEM. HINT", e.g.
 *   "saves/default.dbsave: bad checksum (the file is corrupt). Start fresh with --new, or pick
 *    another file with --save PATH."
 * and, for InUse, "PATH is in use by another dodgeball (pid N). HINT". The CLI prefixes
 * "dodgeball: " and exits 2. No library code prints it.
 */
struct SaveError {
    SaveProblem kind = SaveProblem::Corrupt;
    std::string path;
    std::string problem; ///< no trailing period
    std::string hint;    ///< full sentences, may be empty

    std::string message() const;
};

/** The usual way out: "Start fresh with --new, or pick another file with --save PATH." */
std::string defaultHint();

} // namespace dodge::persist
