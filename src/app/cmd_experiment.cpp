// `dodgeball experiment`: the command line of the experiment harness.
#include "dodge/app/commands.hpp"
#include "dodge/app/experiment.hpp"
#include "dodge/app/options.hpp"
#include "dodge/control/demonstrators.hpp"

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
    std::int64_t trainTicks = 20000;
    std::int64_t evalTicks = 20000;
    int jobs = 0;
    std::string out = "experiment-results";
    bool quiet = false;
    double fsmMistakes = 0.2;
};

void addLearnerFlags(CLI::App& app, ExperimentFlags& f) {
    GameOptions& o = f.game;
    auto& a = o.agent;
    app.add_option("--zones", a.zones, "Zones per side, G")
        ->check(CLI::Range(2, 100))
        ->capture_default_str();
    app.add_option(
           "--alpha", o.alpha, "Laplace prior per successor: a number >= 0, or auto = 1/|S|")
        ->capture_default_str();
    app.add_option("--gamma", a.gamma, "Discount factor in (0, 1]")
        ->check(CLI::Range(1e-9, 1.0))
        ->capture_default_str();
    app.add_option("--epsilon", a.epsilon, "Value iteration stops when the max change <= epsilon")
        ->check(CLI::Range(1e-15, 1.0))
        ->capture_default_str();
    app.add_option("--imitation",
                   a.imitation,
                   "lambda: R'(s,a) = R(s,a) + lambda * log pi_human(a|s) (0 = the paper)")
        ->check(CLI::Range(0.0, 100.0))
        ->capture_default_str();
    app.add_option("--observe",
                   o.observe,
                   "Observation source: own (NPC's moves), human (role-swapped), both")
        ->check(CLI::IsMember({"own", "human", "both"}))
        ->capture_default_str();
    app.add_option("--record-rule",
                   o.zoneRecord,
                   "When the zone level records a transition: change or tick")
        ->check(CLI::IsMember({"change", "tick"}))
        ->capture_default_str();
    app.add_option("--ego-record-rule", o.egoRecord, "Same for the egocentric level")
        ->check(CLI::IsMember({"change", "tick"}))
        ->capture_default_str();
    app.add_flag("--no-fallback",
                 o.noFallback,
                 "Never fall back to the FSM in barely-seen states (the paper's pure conditions)");
    app.add_option("--confidence", a.confidence, "Visits before a state's policy is trusted")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    app.add_option("--replan", a.replan, "Ticks between zone goals (mdp-fsm; ego zone level)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app.add_option("--mdp-share", a.mdpShare, "The share p of the condition 'hybrid'")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    app.add_option(
           "--mistakes", a.mistakes, "Share of the learned NPC's moves replaced by random ones")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    app.add_option("--fsm-mistakes",
                   f.fsmMistakes,
                   "The FSM's deliberate random moves (training, fsm condition, fallback)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    app.add_flag("--ego-opponent",
                 a.egoOpponent,
                 "Add the opponent's direction and distance band to the ego state");
    app.add_option("--reward-hit", a.rewards.hit, "Penalty for being hit")->capture_default_str();
    app.add_option("--reward-near", a.rewards.near, "Penalty for a ball near")
        ->capture_default_str();
    app.add_option("--reward-distance", a.rewards.distance, "Bonus for keeping the safe distance")
        ->capture_default_str();
}

int run(ExperimentFlags& f, std::ostream& out, std::ostream& err) {
    if (const auto e = finalize(f.game)) {
        err << "dodgeball: " << *e << "\n";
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
        if (std::find(known.begin(), known.end(), d) == known.end()) {
            err << "dodgeball: --demonstrator: unknown demonstrator '" << d << "'\n";
            return 2;
        }
        if (std::find(o.demonstrators.begin(), o.demonstrators.end(), d) == o.demonstrators.end()) {
            o.demonstrators.push_back(d);
        }
    }
    if (o.states.empty() || o.conditions.empty() || o.demonstrators.empty()) {
        err << "dodgeball: nothing to run (an empty list)\n";
        return 2;
    }
    return runExperimentCommand(o, f.out, f.quiet, out, err);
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
                    "Comma-separated: sidestepper, kiter, charger, random (default: all)")
        ->delimiter(',');
    sub->add_option("--state", f->states, "Comma-separated state encoders: paper, ego")
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--seeds", f->seeds, "Seeds per (state, condition, demonstrator)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    sub->add_option("--train-ticks", f->trainTicks, "Training ticks (FSM drives, learner watches)")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40))
        ->capture_default_str();
    sub->add_option("--eval-ticks", f->evalTicks, "Evaluation ticks per condition")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40))
        ->capture_default_str();
    sub->add_option("--jobs,-j", f->jobs, "Threads (0 = all cores); results do not depend on it")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    sub->add_option("-o,--out", f->out, "Output directory")->capture_default_str();
    sub->add_flag("--quiet,-q", f->quiet, "Do not print the table");
    addGameFlags(*sub, f->game);
    addLearnerFlags(*sub, *f);
    sub->callback([f, &ctx] { ctx.exitCode = run(*f, std::cout, std::cerr); });
}

} // namespace dodge::app
