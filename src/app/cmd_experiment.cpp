// `dodgeball experiment`: the command line of the experiment harness.
#include "dodge/app/budget.hpp"
#include "dodge/app/commands.hpp"
#include "dodge/app/experiment.hpp"
#include "dodge/app/options.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/external_controller.hpp"
#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <thread>

namespace dodge::app {

namespace {

struct ExperimentFlags {
    GameOptions game; // rules flags (addGameFlags) and the raw learner strings finalize() reads
    std::vector<std::string> conditions = defaultConditionNames();
    std::vector<std::string> demonstrators;
    std::vector<std::string> states{"paper", "ego"};
    int seeds = 10;
    std::int64_t trainTicks = experimentRunDefault("train-ticks"); // kRunSettings
    std::int64_t evalTicks = experimentRunDefault("eval-ticks");
    int jobs = 0;
    std::string out = "experiment-results";
    bool quiet = false;
    double fsmMistakes = 0.2;
    double botTimeout = 1.0;
    std::string botLog = "dodgeball-bot.log";
    std::string evalAgainst;
};

void addExperimentLearnerFlags(CLI::App& app, ExperimentFlags& f) {
    app::addLearnerFlags(app, f.game); // the same learner flags, checks and defaults as the game
    checkAgentRange(app.add_option("--fsm-mistakes",
                                   f.fsmMistakes,
                                   "The FSM's deliberate random moves (training, fsm condition, "
                                   "fallback)"),
                    "fsm mistake rate") // the row a save holds it in
        ->capture_default_str();
    addMemoryFlag(app);
}

int run(ExperimentFlags& f, std::ostream& out, std::ostream& err) {
    if (const core::Status e = finalize(f.game); !e) {
        err << "dodgeball: " << e.message() << "\n";
        return 2;
    }
    ExperimentOptions o;
    o.game = f.game.game;
    o.agent = f.game.agent;
    o.agent.fsm.mistakeRate = f.fsmMistakes;
    o.seeds = f.seeds;
    o.trainTicks = f.trainTicks;
    o.evalTicks = f.evalTicks;
    o.jobs =
        f.jobs > 0 ? f.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    o.states.clear();
    for (const std::string& s : f.states) {
        const auto k = agent::parseStateKind(s);
        if (!k) {
            err << "dodgeball: --state: unknown state '" << s << "' (paper, ego)\n";
            return 2;
        }
        if (std::find(o.states.begin(), o.states.end(), *k) == o.states.end()) {
            o.states.push_back(*k);
        }
        // Each job holds one learner: all of them must fit the memory budget together.
        agent::AgentConfig a = o.agent;
        a.state = *k;
        const std::uint64_t need = learnerBytes(a) * static_cast<std::uint64_t>(o.jobs);
        if (need > core::budget().memoryBytes) {
            err << "dodgeball: --zones " << a.zones << " with --state " << s << " and " << o.jobs
                << " jobs: about " << formatBytes(need) << ", over the memory budget of "
                << formatBytes(core::budget().memoryBytes)
                << "; use fewer zones or --jobs, or raise the budget with --max-memory\n";
            return 2;
        }
    }
    for (const std::string& s : f.conditions) {
        const auto c = parseCondition(s, o.agent.mdpShare);
        if (!c) {
            err << "dodgeball: --conditions: unknown condition '" << s
                << "' (random, fsm, mdp, mdp-fsm, hybrid, hybrid:P with 0<=P<=1, untrained)\n";
            return 2;
        }
        if (std::find(o.conditions.begin(), o.conditions.end(), *c) == o.conditions.end()) {
            o.conditions.push_back(*c);
        }
    }
    const auto known = control::demonstratorNames();
    std::vector<std::string> demos = f.demonstrators;
    if (demos.empty()) {
        demos.assign(known.begin(), known.end());
    }
    for (const std::string& d : demos) {
        std::string name = d;
        if (control::isBotSpec(d)) {
            const auto bot = control::parseBotSpec(d);
            if (!bot) {
                err << "dodgeball: --demonstrator: '" << d << "': no command after cmd:\n";
                return 2;
            }
            name = bot->name;
        } else if (!control::isDemonstratorName(d)) {
            err << "dodgeball: --demonstrator: unknown demonstrator '" << d << "'\n";
            return 2;
        }
        if (std::find(o.demonstrators.begin(), o.demonstrators.end(), name) ==
            o.demonstrators.end()) {
            o.demonstrators.push_back(name);
            o.demonstratorSpecs.push_back(d);
        }
    }
    if (!f.evalAgainst.empty() && !control::isDemonstratorName(f.evalAgainst)) {
        err << "dodgeball: --eval-against: unknown demonstrator '" << f.evalAgainst
            << "' (a built-in one: " << control::demonstratorNamesText() << ")\n";
        return 2;
    }
    o.evalAgainst = f.evalAgainst;
    o.botTimeout = f.botTimeout;
    o.botLog = f.botLog;
    if (o.agent.learnedReward &&
        std::find(o.states.begin(), o.states.end(), agent::StateKind::Ego) == o.states.end()) {
        // With both states, the paper runs keep the fixed reward (they have no option level).
        err << "dodgeball: --reward learned: only the option zone level learns a reward (the ego "
               "state with the default --record-rule)\n";
        return 2;
    }
    if (o.states.empty() || o.conditions.empty() || o.demonstrators.empty()) {
        err << "dodgeball: nothing to run (an empty list)\n";
        return 2;
    }
    try {
        return runExperimentCommand(o, f.out, f.quiet, out, err);
    } catch (const control::BotError& e) {
        err << "dodgeball: --demonstrator: " << e.what() << "\n";
        return 2;
    }
}

} // namespace

void addExperimentCommand(CLI::App& root, CommandContext& ctx) {
    auto f = std::make_shared<ExperimentFlags>();
    CLI::App* sub = root.add_subcommand(
        "experiment",
        "Headless experiments: a scripted demonstrator plays the human's side while the learner "
        "watches (training, FSM driving), then every condition is evaluated against it. Writes "
        "results.csv, summary.csv, timings.csv and plot.svg (see docs/EXPERIMENTS.md).");
    sub->add_option("--conditions",
                    f->conditions,
                    "Comma-separated: random, fsm, mdp, mdp-fsm, hybrid, hybrid:P, untrained")
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--demonstrator",
                    f->demonstrators,
                    "Comma-separated: " + control::demonstratorNamesText() +
                        " (keeperN keeps about N cells from the opponent), or cmd:NAME=COMMAND, "
                        "an external bot (docs/PROTOCOL.md) (default: all built-in but the "
                        "keepers)")
        ->delimiter(',');
    sub->add_option("--eval-against",
                    f->evalAgainst,
                    "Evaluate every condition against this built-in demonstrator instead of the "
                    "one it trained with (e.g. random: an opponent that does not chase)");
    sub->add_option("--bot-timeout",
                    f->botTimeout,
                    "Seconds a cmd: demonstrator may take to answer one message")
        ->check(kFinite)
        ->check(CLI::Range(0.001, 3600.0))
        ->capture_default_str();
    sub->add_option("--bot-log", f->botLog, "File the cmd: demonstrators' stderr is appended to")
        ->capture_default_str();
    sub->add_option("--state", f->states, "Comma-separated state encoders: paper, ego")
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--seeds", f->seeds, "Seeds per (state, condition, demonstrator)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    addExperimentRunFlag(*sub, "train-ticks", f->trainTicks); // the game's range
    addExperimentRunFlag(*sub, "eval-ticks", f->evalTicks);
    sub->add_option("--jobs,-j", f->jobs, "Threads (0 = all cores); results do not depend on it")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    sub->add_option("-o,--out", f->out, "Output directory")->capture_default_str();
    sub->add_flag("--quiet,-q", f->quiet, "Do not print the table");
    addGameFlags(*sub, f->game);
    addExperimentLearnerFlags(*sub, *f);
    sub->callback([f, &ctx] { ctx.exitCode = run(*f, std::cout, std::cerr); });
}

} // namespace dodge::app
