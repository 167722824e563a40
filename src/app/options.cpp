// Shared command-line flags for the game rules and the learning NPC.
#include "dodge/app/options.hpp"

#include "dodge/agent/mdp_level.hpp"
#include "dodge/agent/zones.hpp"
#include "dodge/app/budget.hpp"
#include "dodge/core/limits.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>

namespace dodge::app {

/** Reject NaN and infinities, which CLI::Range lets through (NaN compares false both ways). */
const CLI::Validator kFinite(
    [](std::string& text) -> std::string {
        double v = 0;
        const char* e = text.data() + text.size();
        const auto r = std::from_chars(text.data(), e, v);
        if (r.ec != std::errc{} || r.ptr != e || !std::isfinite(v)) {
            return "expected a finite number, got '" + text + "'";
        }
        return {};
    },
    "FINITE");

/** A seed is 0 .. 2^64-1 in plain digits: CLI11 alone wraps "-1" and saturates overflow. */
const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* e = text.data() + text.size();
        const auto r = std::from_chars(text.data(), e, v);
        if (text.empty() || text[0] < '0' || text[0] > '9' || r.ec != std::errc{} || r.ptr != e) {
            return "expected an integer 0..18446744073709551615, got '" + text + "'";
        }
        return {};
    },
    "SEED");

void addGameFlags(CLI::App& app, GameOptions& o) {
    for (std::size_t i = 0; i < core::kGameSettingCount; ++i) {
        const core::GameSetting& s = core::kGameSettings[i];
        if ((s.use & core::kUseFlag) == 0) {
            continue;
        }
        const std::string flag = "--" + std::string(s.name);
        CLI::Option* opt = nullptr;
        switch (s.type) {
        case core::SettingType::Size:
            // Parsed and checked by finalize() (the text holds both sides).
            opt = app.add_option(
                flag,
                o.arena,
                fmt::format("{} ({}..{} x {}..{})", s.help, s.lo, s.hi, s.lo2, s.hi2));
            break;
        case core::SettingType::Seed:
            opt = app.add_option(flag, o.game.*s.seed, std::string(s.help))->check(kSeed);
            break;
        case core::SettingType::Int:
            opt = app.add_option(flag, o.game.*s.member, std::string(s.help))
                      ->check(CLI::Range(s.lo, s.hi));
            break;
        }
        o.gameFlags[i] = opt->capture_default_str();
    }
    o.tpsOpt = app.add_option("--tps", o.tps, "Ticks per second")
                   ->check(kFinite)
                   ->check(CLI::Range(core::kMinTps, core::kMaxTps))
                   ->capture_default_str();
}

void addLearnerFlags(CLI::App& app, GameOptions& o) {
    auto& a = o.agent;
    app.add_option("--zones", a.zones, "Zones per side, G (paper state has 2*G^4 states)")
        ->check(CLI::Range(core::kMinZones, core::kMaxZones))
        ->capture_default_str();
    o.alphaOpt = app.add_option("--alpha",
                                o.alpha,
                                "Laplace prior per successor: a number >= 0, or auto = 1/|S|")
                     ->capture_default_str();
    o.gammaOpt =
        app.add_option("--gamma", a.gamma, "Discount factor in (0, 1]")
            ->check(kFinite)
            ->check(CLI::Validator(
                [](std::string& text) -> std::string {
                    // kFinite ran first: a finite number. Not CLI::Range, whose message
                    // ("not in range 0.000000 to 1.000000") hides the open end.
                    const double v = std::stod(text);
                    return v > 0.0 && v <= 1.0
                               ? std::string()
                               : "expected a number in (0, 1] (0 excluded), got '" + text + "'";
                },
                "(0, 1]"))
            ->capture_default_str();
    app.add_option("--epsilon", a.epsilon, "Value iteration stops when the max change <= epsilon")
        ->check(kFinite)
        ->check(CLI::Range(1e-15, 1.0))
        ->capture_default_str();
    o.imitationOpt =
        app.add_option(
               "--imitation",
               o.imitation,
               "beta, the weight of log pi_player: soft policy pi ~ pi_player^beta "
               "exp(Q/tau); greedy: the reward term beta * log pi_player(a|s); auto = 1 for "
               "soft, 0 for greedy (the paper); 0..100")
            ->capture_default_str();
    app.add_option("--policy",
                   o.policy,
                   "How the learned levels act: greedy (argmax, the paper), soft (imitates the "
                   "player where it costs at most --value-loss), auto (greedy for paper, soft "
                   "for ego)")
        ->check(CLI::IsMember({"auto", "greedy", "soft"}))
        ->capture_default_str();
    app.add_option("--value-loss",
                   a.valueLoss,
                   "Soft policy: the most a decision may lose in expected Q, in reward units")
        ->check(kFinite)
        ->check(CLI::Range(0.0, 1e6))
        ->capture_default_str();
    app.add_option("--hold-ticks",
                   a.holdTicks,
                   "Option zone level: ticks a hold (and a takeover segment) lasts at most")
        ->check(CLI::Range(1, agent::kMaxHoldTicks))
        ->capture_default_str();
    app.add_option("--half-life",
                   a.halfLife,
                   "Fade old observations, half-life in ticks (0 = off; else at least 1)")
        ->check(kFinite)
        ->check(CLI::Range(0.0, 1e12))
        ->capture_default_str();
    app.add_option("--observe",
                   o.observe,
                   "Observation source: own (NPC's moves), human (role-swapped), both")
        ->check(CLI::IsMember({"own", "human", "both"}))
        ->capture_default_str();
    app.add_option("--record-rule",
                   o.zoneRecord,
                   "When the zone level records a transition: change (state changed), tick, "
                   "option (ego only: the options its executor runs, a semi-MDP), or auto "
                   "(change for the paper state, option for ego)")
        ->check(CLI::IsMember({"auto", "change", "tick", "option"}))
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
    app.add_option("--mdp-share", a.mdpShare, "hybrid: share of ticks the MDP steers")
        ->check(kFinite)
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    o.mistakesOpt =
        app.add_option("--mistakes",
                       a.mistakes,
                       "Difficulty: share of the learned NPC's moves replaced by random ones")
            ->check(kFinite)
            ->check(CLI::Range(0.0, 1.0))
            ->capture_default_str();
    app.add_option("--return-fire",
                   a.returnFire,
                   "Under threat, keep a throwing chance while standing is safe (true/false)")
        ->capture_default_str();
    app.add_option("--engage-after",
                   a.engageTicks,
                   "Ticks without a throw after which the FSM seeks a line (0 = never)")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    app.add_flag("--ego-opponent",
                 a.egoOpponent,
                 "Add the opponent's direction and distance band to the ego state (14 208 states)");
    app.add_option("--reward-hit", a.rewards.hit, "Penalty for being hit")
        ->check(kFinite)
        ->check(CLI::Range(-1e6, 1e6))
        ->capture_default_str();
    app.add_option("--reward-near", a.rewards.near, "Penalty for a ball near")
        ->check(kFinite)
        ->check(CLI::Range(-1e6, 1e6))
        ->capture_default_str();
    app.add_option("--reward-distance", a.rewards.distance, "Bonus for keeping the safe distance")
        ->check(kFinite)
        ->check(CLI::Range(-1e6, 1e6))
        ->capture_default_str();
    app.add_option("--reward-line",
                   a.rewards.line,
                   "Bonus per tick with a throwing chance (the zone options level's)")
        ->check(kFinite)
        ->check(CLI::Range(-1e6, 1e6))
        ->capture_default_str();
}

void addAgentFlags(CLI::App& app, GameOptions& o) {
    app.add_option("--state", o.state, "State encoder: ego (ours, default) or paper")
        ->check(CLI::IsMember({"ego", "paper"}))
        ->capture_default_str();
    app.add_option("--mode", o.modeName, "NPC mode once a policy exists: fsm, mdp, mdp-fsm, hybrid")
        ->check(CLI::IsMember({"fsm", "mdp", "mdp-fsm", "hybrid"}))
        ->capture_default_str();
    app.add_option("--train-ticks",
                   o.trainTicks,
                   "Ticks of FSM training before the policy is computed (0 = only by key)")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40))
        ->capture_default_str();
    addLearnerFlags(app, o);
    app.add_option("--kl-threshold",
                   o.klThreshold,
                   "Play: re-solve in the background when the model's divergence D reaches this")
        ->check(kFinite)
        ->check(CLI::Range(0.0, 1e9))
        ->capture_default_str();
    app.add_option("--min-solve-interval",
                   o.minSolveInterval,
                   "Play: ticks between two background re-solves")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40))
        ->capture_default_str();
}

std::optional<std::string> finalize(GameOptions& o) {
    const auto given = [](const CLI::Option* opt) { return opt != nullptr && opt->count() > 0; };
    o.gammaGiven = given(o.gammaOpt);
    o.alphaGiven = given(o.alphaOpt);
    o.imitationGiven = given(o.imitationOpt);
    o.mistakesGiven = given(o.mistakesOpt);
    for (const core::GameSetting& s : core::kGameSettings) {
        if (s.type == core::SettingType::Size && (s.use & core::kUseFlag) != 0 &&
            !core::parseSetting(s, o.arena, o.game)) {
            return fmt::format(
                "--{}: expected {}, got '{}'", s.name, core::settingExpects(s), o.arena);
        }
    }
    o.agent.state = *agent::parseStateKind(o.state);
    o.mode = *agent::parseMode(o.modeName);
    o.agent.source = *agent::parseSource(o.observe);
    if (o.zoneRecord == "auto") {
        o.agent.zoneRecord.reset(); // the state's own rule: change for paper, tick for ego
    } else {
        o.agent.zoneRecord = *agent::parseRecordRule(o.zoneRecord);
    }
    o.agent.egoRecord = *agent::parseRecordRule(o.egoRecord);
    if (o.agent.zoneRecord == agent::RecordRule::Option && o.agent.state != agent::StateKind::Ego) {
        return std::string("--record-rule option: only the ego state has an option zone level");
    }
    o.agent.policy = o.policy == "auto"
                         ? std::nullopt
                         : std::optional<agent::PolicyKind>(*agent::parsePolicyKind(o.policy));
    if (o.imitation == "auto") {
        o.agent.imitation.reset();
    } else {
        double v = -1;
        const char* e = o.imitation.data() + o.imitation.size();
        const auto r = std::from_chars(o.imitation.data(), e, v);
        if (r.ec != std::errc{} || r.ptr != e || !(v >= 0 && v <= 100)) {
            return fmt::format("--imitation: expected a number in 0..100 or 'auto', got '{}'",
                               o.imitation);
        }
        o.agent.imitation = v;
    }
    o.agent.fallback = !o.noFallback;
    if (o.alpha == "auto") {
        o.agent.alpha.reset();
    } else {
        double v = -1;
        const char* e = o.alpha.data() + o.alpha.size();
        const auto r = std::from_chars(o.alpha.data(), e, v);
        if (r.ec != std::errc{} || r.ptr != e || !(v >= 0) || !std::isfinite(v)) {
            return fmt::format("--alpha: expected a number >= 0 or 'auto', got '{}'", o.alpha);
        }
        o.agent.alpha = v;
    }
    if (o.agent.halfLife > 0 && o.agent.halfLife < 1) {
        return fmt::format("--half-life: expected 0 (off) or at least 1 tick, got {}",
                           o.agent.halfLife);
    }
    const int maxG = agent::ZoneGrid::maxZones(o.game.width, o.game.height);
    if (o.agent.zones > maxG) {
        return fmt::format("--zones: {} zones per side do not fit a {}x{} arena (at most {})",
                           o.agent.zones,
                           o.game.width,
                           o.game.height,
                           maxG);
    }
    // Estimated before anything is allocated: --zones 100 would be 2e8 states.
    if (auto over = checkLearnerBudget(o.agent)) {
        return over;
    }
    return std::nullopt;
}

} // namespace dodge::app
