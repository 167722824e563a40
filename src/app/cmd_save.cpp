// `dodgeball save info PATH` and `dodgeball mdp export --save PATH [-o FILE] [--level zone|ego]`.
#include "dodge/agent/agent_settings.hpp"
#include "dodge/agent/reward_features.hpp"
#include "dodge/app/budget.hpp"
#include "dodge/app/commands.hpp"
#include "dodge/app/save_session.hpp"
#include "dodge/core/result.hpp"
#include "dodge/core/settings.hpp"
#include "dodge/learning/value_iteration.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"
#include "dodge/persist/save_export.hpp"
#include "dodge/persist/save_store.hpp"
#include "dodge/version.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <memory>
#include <sys/stat.h>
#include <unistd.h>

namespace dodge::app {

namespace {

std::string utc(std::int64_t seconds) {
    const auto t = static_cast<std::time_t>(seconds);
    std::tm tm{};
    if (::gmtime_r(&t, &tm) == nullptr) {
        return fmt::format("{} s", seconds);
    }
    char buf[32];
    const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
    return n > 0 ? std::string(buf, n) : fmt::format("{} s", seconds);
}

std::string num(double v) {
    return persist::formatNumber(v);
}
std::string levelLine(const persist::SavedLevel& l) {
    return fmt::format("{} states, {} actions, {} observations, {} pairs, {} nonzeros, {} human "
                       "actions",
                       l.states,
                       l.actions,
                       l.records,
                       l.pairs.size(),
                       l.nonZeros(),
                       l.human.size());
}

/** What the saved solve's residual is and what its bound bounds (persist::savedStopRule). */
std::string stopLine(const persist::SavedPolicy& p, const agent::AgentConfig& a) {
    const learning::StopRule rule = persist::savedStopRule(p);
    const double threshold = learning::stopThreshold(rule, a.epsilon, a.gamma);
    const double bound = learning::stopBound(rule, a.epsilon, a.gamma);
    if (rule == learning::StopRule::Span) {
        return fmt::format("span {} (the span rule: stops below {:.2g}; the policy is then "
                           "within {:.2g} of optimal, V only up to an offset)",
                           num(p.residual),
                           threshold,
                           bound);
    }
    return fmt::format("max-norm residual {} (stops at <= {:.2g}; |V - V*| < {:.2g})",
                       num(p.residual),
                       threshold,
                       bound);
}

std::string policyLine(const persist::SavedLevel& l, const agent::AgentConfig& a) {
    if (!l.solved) {
        return "none";
    }
    const persist::SavedPolicy& p = *l.solved;
    std::string line = fmt::format("solved at tick {} from {} observations: {} sweeps, {}, {}",
                                   p.tickAtSolve,
                                   p.observationsAtSolve,
                                   p.sweeps,
                                   stopLine(p, a),
                                   p.converged ? "converged" : "not converged");
    if (l.records > p.observationsAtSolve) {
        line += fmt::format(" ({} observations since)", l.records - p.observationsAtSolve);
    }
    return line;
}

/** The learned reward of a solve: where it came from and each weight beside the hand-set one. */
std::string learnedRewardLine(const persist::SavedPolicy& p) {
    std::string line = fmt::format("learned from {} player options (log-likelihood {}, {} "
                                   "iterations, {}); weight (hand-set):",
                                   num(p.rewardObservations),
                                   fmt::format("{:.1f}", p.rewardLogLikelihood),
                                   p.rewardIterations,
                                   p.rewardConverged ? "converged" : "not converged yet");
    for (std::size_t k = 0; k < p.rewardWeights.size(); ++k) {
        line += fmt::format("{} {} {} ({})",
                            k == 0 ? "" : ",",
                            agent::rewardFeatureName(static_cast<int>(k)),
                            fmt::format("{:.3g}", p.rewardWeights[k]),
                            fmt::format("{:.3g}", p.rewardHandSet[k]));
    }
    return line;
}

/**
 * Fails with why writing to `output` would destroy a save: it is the save being exported, its
 * backup, or any file that starts like a save (checked through the same inode, so a link or
 * another spelling of the path counts too).
 */
core::Status wouldDestroySave(const std::string& output, const std::string& save) {
    struct stat out {};
    if (::stat(output.c_str(), &out) != 0) {
        return {}; // nothing there yet
    }
    for (const std::string& p : {save, persist::backupPath(save)}) {
        struct stat st {};
        if (::stat(p.c_str(), &st) == 0 && st.st_dev == out.st_dev && st.st_ino == out.st_ino) {
            return core::Status::fail(p == save ? "it is the save being exported"
                                                : "it is the save's backup");
        }
    }
    if (S_ISREG(out.st_mode)) {
        // Only the magic: the first 8 bytes.
        const int fd = ::open(output.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
        if (fd >= 0) {
            std::array<unsigned char, persist::kMagic.size()> head{};
            const ssize_t n = ::read(fd, head.data(), head.size());
            ::close(fd);
            if (n == static_cast<ssize_t>(head.size()) && head == persist::kMagic) {
                return core::Status::fail("it is a dodgeball save");
            }
        }
    }
    return {};
}

/**
 * The hint of a load error for the read-only commands: the game's hints suggest --new and
 * --save PATH, which `save info` and `mdp export` do not have. What they can use is kept: a
 * good backup to copy back, and --max-memory.
 */
std::string readerHint(const persist::SaveError& e) {
    if (e.kind == persist::SaveProblem::TooLarge) {
        return e.hint;
    }
    if (e.hint.rfind("The backup ", 0) == 0) {
        const std::size_t end = e.hint.find("to go back to it.");
        return end == std::string::npos ? std::string() : e.hint.substr(0, end + 17);
    }
    if (e.kind == persist::SaveProblem::TooNew) {
        return "Read it with the newer dodgeball that wrote it.";
    }
    return {};
}

/** Load for the read-only commands: the error is printed, the file never touched. */
std::optional<persist::LoadedSave> loadForReading(const std::string& path, std::ostream& err) {
    auto loaded = persist::loadSave(path);
    if (auto* e = std::get_if<persist::SaveError>(&loaded)) {
        if (e->kind == persist::SaveProblem::Missing) {
            e->problem = "no such file";
        }
        e->hint = readerHint(*e);
        err << "dodgeball: " << e->message() << "\n";
        return std::nullopt;
    }
    return std::move(std::get<persist::LoadedSave>(loaded));
}

} // namespace

int runSaveInfo(const std::string& path, std::ostream& out, std::ostream& err) {
    auto loaded = loadForReading(path, err);
    if (!loaded) {
        return 2;
    }
    const persist::SaveData& d = loaded->data;
    const persist::FrameInfo& f = loaded->frame;
    const core::GameConfig& g = d.game;
    const agent::AgentConfig& a = d.agent;
    std::string s;
    auto row = [&s](std::string_view key, const std::string& value) {
        s += fmt::format("{:<16}{}\n", key, value);
    };
    if (loaded->fromBackup) {
        row("note", fmt::format("{} is missing: showing its backup", path));
    }
    row("save",
        fmt::format("{} ({} bytes; content {} bytes{})",
                    loaded->from,
                    f.fileBytes,
                    f.rawBytes,
                    (f.flags & persist::kFlagDeflate) != 0 ? ", deflated" : ""));
    row("format",
        fmt::format("{}.{} (this dodgeball {} reads {}.0 to {}.{})",
                    f.major,
                    f.minor,
                    kVersion,
                    persist::kFormatMajor,
                    persist::kFormatMajor,
                    persist::kFormatMinor));
    row("written by", "dodgeball " + d.meta.program);
    row("created", utc(d.meta.created));
    row("updated", utc(d.meta.updated));
    row("observations", std::to_string(d.observations()));
    row("ticks observed", std::to_string(d.meta.ticksObserved));
    row("arena", persist::describeArena(g) + "; " + core::describeSettings(g, false));
    for (const auto& [name, text] : agent::describeAgentSettings(a)) {
        row(name, text);
    }
    for (const persist::SavedLevel& l : d.levels) {
        const char* name = l.kind == persist::LevelKind::Zone ? "level zone" : "level ego";
        row(name, levelLine(l));
        row("  policy", policyLine(l, a));
        if (l.solved && !l.solved->rewardWeights.empty()) {
            row("  reward", learnedRewardLine(*l.solved));
        }
    }
    out << s;
    out.flush();
    if (!out) {
        err << "dodgeball: save info: cannot write the output: " << std::strerror(errno) << "\n";
        return 1;
    }
    return 0;
}

int runMdpExport(const MdpExportOptions& o, std::ostream& out, std::ostream& err) {
    const persist::LevelKind kind =
        o.level == "ego" ? persist::LevelKind::Ego : persist::LevelKind::Zone;
    if (o.level != "zone" && o.level != "ego") {
        err << "dodgeball mdp export: --level: expected zone or ego, got '" << o.level << "'\n";
        return 2;
    }
    auto loaded = loadForReading(o.save, err);
    if (!loaded) {
        return 2;
    }
    if (loaded->fromBackup) {
        err << "dodgeball: " << o.save << " is missing: exporting its backup " << loaded->from
            << "\n";
    }
    const persist::SaveData& d = loaded->data;
    const persist::SavedLevel* level = persist::findLevel(d, kind);
    if (level == nullptr) {
        err << "dodgeball mdp export: " << loaded->from << ": no ego level (the save uses state "
            << agent::stateKindName(d.agent.state) << "); use --level zone\n";
        return 2;
    }
    if (level->solved && level->records != level->solved->observationsAtSolve) {
        err << "dodgeball mdp export: note: " << level->records - level->solved->observationsAtSolve
            << " observations came after the stored policy was solved; mdp solve gives the policy "
               "the game would compute now\n";
    }
    if (o.output == "-") {
        if (!persist::exportMdp(d, kind, out) || !out.flush()) {
            err << "dodgeball mdp export: cannot write the output: " << std::strerror(errno)
                << "\n";
            return 1;
        }
        return 0;
    }
    if (!o.force) {
        if (const core::Status why = wouldDestroySave(o.output, o.save); !why) {
            err << "dodgeball mdp export: -o " << o.output << ": " << why.message()
                << "; refusing to overwrite it with text (give --force to replace it anyway)\n";
            return 2;
        }
    }
    std::ofstream file(o.output, std::ios::binary | std::ios::trunc);
    if (!file || !persist::exportMdp(d, kind, file) || !file.flush()) {
        err << "dodgeball mdp export: cannot write " << o.output << "\n";
        return 1;
    }
    return 0;
}

void addMdpExportCommand(CLI::App& mdp, CommandContext& ctx) {
    auto opts = std::make_shared<MdpExportOptions>();
    CLI::App* ex = mdp.add_subcommand(
        "export", "Write a save's learned model as a dodgeball-mdp 1 file (input of mdp solve)");
    ex->add_option("--save", opts->save, "The save to export")->required();
    ex->add_option("-o,--output", opts->output, "Output file (- for stdout)")
        ->capture_default_str();
    ex->add_option("--level", opts->level, "Which level: zone (always there) or ego")
        ->check(CLI::IsMember({"zone", "ego"}))
        ->capture_default_str();
    ex->add_flag("--force", opts->force, "Let -o replace a file that is a save");
    addMemoryFlag(*ex);
    ex->callback([opts, &ctx] { ctx.exitCode = runMdpExport(*opts, std::cout, std::cerr); });
}

void addSaveCommands(CLI::App& root, CommandContext& ctx) {
    CLI::App* save = root.add_subcommand("save", "Inspect saves (see docs/SAVES.md)");
    save->require_subcommand(1);
    auto path = std::make_shared<std::string>();
    CLI::App* info = save->add_subcommand("info", "Print a save's metadata");
    info->add_option("PATH", *path, "The save file")->required();
    addMemoryFlag(*info);
    info->callback([path, &ctx] { ctx.exitCode = runSaveInfo(*path, std::cout, std::cerr); });
}

} // namespace dodge::app
