// The experiment harness: condition parsing, determinism whatever --jobs, independence of list
// order, the output files, and the robust learning finding with its seeds and margins.
#include "dodge/app/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <sys/wait.h>

using namespace dodge;
using app::Condition;

namespace {

app::ExperimentOptions smallOptions() {
    app::ExperimentOptions o;
    for (const char* c : {"random", "fsm", "mdp", "mdp-fsm", "hybrid", "hybrid:0.5", "untrained"}) {
        o.conditions.push_back(*app::parseCondition(c, 0.9));
    }
    o.demonstrators = {"sidestepper", "kiter"};
    o.seeds = 2;
    o.trainTicks = 2000;
    o.evalTicks = 1000;
    o.jobs = 1;
    return o;
}

std::string readFile(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    REQUIRE_MESSAGE(in.good(), "cannot open " << p.string());
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/** The per-seed values of one column for one (state, condition, demonstrator) by name. */
std::vector<double> values(const app::ExperimentOptions& o,
                           const app::ExperimentResults& r,
                           std::string_view column,
                           std::string_view condition) {
    std::size_t ci = 0;
    while (ci < o.conditions.size() && o.conditions[ci].name != condition) {
        ++ci;
    }
    REQUIRE(ci < o.conditions.size());
    for (const app::MetricColumn& c : app::metricColumns()) {
        if (column == c.name) {
            return app::columnValues(r, c, 0, ci, 0);
        }
    }
    FAIL("no column " << column);
    return {};
}

} // namespace

TEST_CASE("experiment: conditions parse, hybrid:P included, unknown ones refused") {
    CHECK(app::parseCondition("mdp", 0.9)->kind == Condition::Kind::Mdp);
    CHECK(app::parseCondition("mdp-fsm", 0.9)->kind == Condition::Kind::MdpFsm);
    CHECK(app::parseCondition("untrained", 0.9)->kind == Condition::Kind::Untrained);
    const auto h = app::parseCondition("hybrid", 0.8);
    REQUIRE(h);
    CHECK(h->share == doctest::Approx(0.8));
    CHECK(h->name == "hybrid");
    const auto h5 = app::parseCondition("hybrid:0.50", 0.9);
    REQUIRE(h5);
    CHECK(h5->kind == Condition::Kind::Hybrid);
    CHECK(h5->share == doctest::Approx(0.5));
    CHECK(h5->name == "hybrid:0.5");
    CHECK_FALSE(app::parseCondition("hybrid:1.5", 0.9));
    CHECK_FALSE(app::parseCondition("hybrid:", 0.9));
    CHECK_FALSE(app::parseCondition("hybrid:0.5x", 0.9));
    CHECK_FALSE(app::parseCondition("mdp2", 0.9));
}

TEST_CASE("experiment: byte-identical results whatever the number of jobs") {
    app::ExperimentOptions o = smallOptions();
    o.jobs = 1;
    const app::ExperimentResults r1 = app::runExperiment(o);
    o.jobs = 2;
    const app::ExperimentResults r2 = app::runExperiment(o);
    CHECK(r2.jobs == 2);
    // 2 states x 7 conditions x 2 demonstrators x 2 seeds.
    CHECK(r1.runs.size() == 56);
    CHECK(app::resultsCsv(o, r1) == app::resultsCsv(o, r2));
    CHECK(app::summaryCsv(o, r1) == app::summaryCsv(o, r2));
    CHECK(app::resultTable(o, r1) == app::resultTable(o, r2));
    CHECK(app::plotSvg(o, r1) == app::plotSvg(o, r2));
}

TEST_CASE("experiment: a run depends on its (seed, demonstrator), not on list order or states") {
    app::ExperimentOptions a = smallOptions();
    a.conditions = {*app::parseCondition("random", 0.9),
                    *app::parseCondition("fsm", 0.9),
                    *app::parseCondition("mdp", 0.9)};
    app::ExperimentOptions b = a;
    std::reverse(b.demonstrators.begin(), b.demonstrators.end());
    std::reverse(b.conditions.begin(), b.conditions.end());
    b.states = {agent::StateKind::Ego};
    const app::ExperimentResults ra = app::runExperiment(a);
    const app::ExperimentResults rb = app::runExperiment(b);
    const auto row = [](const app::ExperimentOptions& o,
                        const app::ExperimentResults& r,
                        agent::StateKind st,
                        std::string_view cond,
                        std::string_view demo,
                        int seed) {
        for (const app::RunResult& run : r.runs) {
            if (o.states[run.key.state] == st && o.conditions[run.key.condition].name == cond &&
                o.demonstrators[run.key.demonstrator] == demo && run.key.seed == seed) {
                std::string s;
                for (const app::MetricColumn& c : app::metricColumns()) {
                    s += std::to_string(c.get(run)) + ",";
                }
                return s;
            }
        }
        FAIL("missing run");
        return std::string();
    };
    // What the NPC did (the training-cost columns differ between encoders by design).
    const auto behaviour = [](const app::ExperimentOptions& o,
                              const app::ExperimentResults& r,
                              agent::StateKind st,
                              std::string_view cond) {
        for (const app::RunResult& run : r.runs) {
            if (o.states[run.key.state] == st && o.conditions[run.key.condition].name == cond &&
                o.demonstrators[run.key.demonstrator] == "kiter" && run.key.seed == 2) {
                std::string s;
                for (const app::MetricColumn& c : app::metricColumns()) {
                    const std::string_view n = c.name;
                    if (n != "observations" && n.find("_pairs") == n.npos &&
                        n.find("_sweeps") == n.npos) {
                        s += std::to_string(c.get(run)) + ",";
                    }
                }
                return s;
            }
        }
        FAIL("missing run");
        return std::string();
    };
    for (const char* cond : {"random", "fsm", "mdp"}) {
        for (const char* demo : {"sidestepper", "kiter"}) {
            for (int seed : {1, 2}) {
                CHECK(row(a, ra, agent::StateKind::Ego, cond, demo, seed) ==
                      row(b, rb, agent::StateKind::Ego, cond, demo, seed));
            }
        }
    }
    // Paired design: the encoder does not enter the seeds and random/fsm never consult the
    // learner, so their runs are identical under both states.
    for (const char* cond : {"random", "fsm"}) {
        CHECK(behaviour(a, ra, agent::StateKind::Paper, cond) ==
              behaviour(a, ra, agent::StateKind::Ego, cond));
    }
}

TEST_CASE("experiment: output files, documented columns, table and plot") {
    app::ExperimentOptions o = smallOptions();
    o.seeds = 1;
    o.demonstrators = {"charger"};
    o.conditions = {*app::parseCondition("random", 0.9), *app::parseCondition("mdp", 0.9)};
    const auto dir = std::filesystem::temp_directory_path() / "dodge_experiment_test";
    std::filesystem::remove_all(dir);
    std::ostringstream out;
    std::ostringstream err;
    REQUIRE(app::runExperimentCommand(o, dir.string(), false, out, err) == 0);
    CHECK(err.str().empty());
    const std::string results = readFile(dir / "results.csv");
    const std::string summary = readFile(dir / "summary.csv");
    const std::string timings = readFile(dir / "timings.csv");
    const std::string svg = readFile(dir / "plot.svg");
    CHECK(results.rfind("state,condition,demonstrator,seed,game_seed,zones,alpha,", 0) == 0);
    CHECK(results.find(",npc_hit_rate,") != std::string::npos);
    CHECK(results.find(",stuck_index,") != std::string::npos);
    const std::string header = results.substr(0, results.find('\n'));
    CHECK(header.find("_ms") == std::string::npos); // no wall-clock in the results
    CHECK(header.find("time") == std::string::npos);
    CHECK(std::count(results.begin(), results.end(), '\n') == 1 + 2 * 2);
    CHECK(std::count(summary.begin(), summary.end(), '\n') == 1 + 2 * 2);
    CHECK(summary.find("npc_hit_rate_mean,npc_hit_rate_ci") != std::string::npos);
    CHECK(timings.rfind("state,demonstrator,seed,phase,ms\n", 0) == 0);
    CHECK(timings.find("eval:mdp") != std::string::npos);
    CHECK(svg.rfind("<svg ", 0) == 0);
    CHECK(svg.find("</svg>\n") == svg.size() - 7);
    CHECK(svg.find("vs charger") != std::string::npos);
    CHECK(svg.find("stuck index") != std::string::npos);
    CHECK(out.str().find("ego   mdp") != std::string::npos);
    // Every results.csv column is documented in docs/EXPERIMENTS.md.
    const std::string doc =
        readFile(std::filesystem::path(DODGE_TEST_DATA) / ".." / ".." / "docs" / "EXPERIMENTS.md");
    std::istringstream cols(header);
    for (std::string col; std::getline(cols, col, ',');) {
        CHECK_MESSAGE(doc.find("`" + col + "`") != std::string::npos,
                      "column " << col << " is not documented");
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("experiment: the binary writes byte-identical results.csv for --jobs 1 and 2") {
    const auto dir = std::filesystem::temp_directory_path() / "dodge_experiment_cli_test";
    std::filesystem::remove_all(dir);
    const std::string args = " experiment -q --seeds 2 --train-ticks 1500 --eval-ticks 800 "
                             "--demonstrator sidestepper,random --conditions mdp,hybrid:0.7,fsm";
    for (int j : {1, 2}) {
        const std::string cmd = std::string(DODGE_BINARY) + args + " --jobs " + std::to_string(j) +
                                " -o " + (dir / std::to_string(j)).string() + " > /dev/null";
        REQUIRE(std::system(cmd.c_str()) == 0);
    }
    CHECK(readFile(dir / "1" / "results.csv") == readFile(dir / "2" / "results.csv"));
    CHECK(readFile(dir / "1" / "summary.csv") == readFile(dir / "2" / "summary.csv"));
    const std::string bad = std::string(DODGE_BINARY) + " experiment --conditions mdp,nope -o " +
                            (dir / "bad").string() + " > /dev/null 2>&1";
    CHECK(WEXITSTATUS(std::system(bad.c_str())) == 2);
    std::filesystem::remove_all(dir);
}

// The robust finding, asserted with its margins. Configuration: ego state, the sidestepper,
// seeds 1..8, 20 000 training + 5 000 evaluation ticks (the training length). Measured
// (these exact seeds), hits per ball thrown at the NPC:
//   random 0.474 0.400 0.447 0.369 0.500 0.425 0.430 0.449 (mean 0.437)
//   mdp    0.000 0.018 0.000 0.000 0.000 0.000 0.000 0.000 (mean 0.002)
//   hybrid 0.010 0.032 0.027 0.000 0.035 0.000 0.009 0.009 (mean 0.015)
// Asserted: Welch's t of random minus each learned mode above 6 (one-sided p < 0.001 at the
// about 7 Welch df; measured t is about 30), a mean difference of at least 0.25 hits per ball, and
// every learned seed below every random seed (a rank bound: the chance of that under "no
// difference" is 1 / C(16, 8) = 1/12870). The engine is deterministic, so this changes only when
// the game, the learner or the seeding does.
TEST_CASE("experiment: with the ego state mdp and hybrid are hit far less than random" *
          doctest::test_suite("slow")) {
    app::ExperimentOptions o;
    o.states = {agent::StateKind::Ego};
    o.demonstrators = {"sidestepper"};
    for (const char* c : {"random", "mdp", "hybrid"}) {
        o.conditions.push_back(*app::parseCondition(c, 0.9));
    }
    o.seeds = 8;
    o.trainTicks = 20000;
    o.evalTicks = 5000;
    o.jobs = 2;
    const app::ExperimentResults r = app::runExperiment(o);
    const std::vector<double> random = values(o, r, "npc_hit_rate", "random");
    REQUIRE(random.size() == 8);
    for (const char* learned : {"mdp", "hybrid"}) {
        const std::vector<double> v = values(o, r, "npc_hit_rate", learned);
        const auto w = agent::metrics::welch(random, v);
        const auto mr = agent::metrics::meanCi(random);
        const auto ml = agent::metrics::meanCi(v);
        INFO(learned << ": random mean " << mr.mean << ", learned mean " << ml.mean << ", Welch t "
                     << w.t << " (df " << w.df << ")");
        CHECK(w.t > 6.0);
        CHECK(mr.mean - ml.mean >= 0.25);
        CHECK(*std::max_element(v.begin(), v.end()) <
              *std::min_element(random.begin(), random.end()));
    }
}

TEST_CASE("experiment: the movement, engagement and style columns are present and finite") {
    app::ExperimentOptions o = smallOptions();
    o.seeds = 1;
    o.trainTicks = 1000;
    o.evalTicks = 1500;
    o.states = {agent::StateKind::Ego};
    o.demonstrators = {"lefty", "sniper", "brawler", "wallrunner"};
    o.conditions = {*app::parseCondition("fsm", 0.9), *app::parseCondition("mdp", 0.9)};
    const app::ExperimentResults r = app::runExperiment(o);
    REQUIRE(r.runs.size() == 8);
    const std::string results = app::resultsCsv(o, r);
    const std::string summary = app::summaryCsv(o, r);
    for (const char* col : {"npc_jitter",
                            "demo_jitter",
                            "npc_balls_at_per_1000",
                            "npc_throws_per_1000",
                            "demo_balls_at_per_1000",
                            "demo_throws_per_1000",
                            "stalemates",
                            "npc_side_compass",
                            "npc_side_ball",
                            "demo_side_compass",
                            "demo_side_ball",
                            "imitation_jsd",
                            "imitation_jsd4",
                            "mean_distance",
                            "demo_train_distance",
                            "demo_stand_share",
                            "npc_stand_share"}) {
        const std::string name = col;
        CAPTURE(name);
        CHECK(results.find(std::string(",") + col + ",") != std::string::npos);
        CHECK(summary.find(std::string(",") + col + "_mean,") != std::string::npos);
        const app::MetricColumn* c = nullptr;
        for (const app::MetricColumn& m : app::metricColumns()) {
            c = std::string_view(m.name) == col ? &m : c;
        }
        REQUIRE(c != nullptr);
        for (const app::RunResult& run : r.runs) {
            const std::string demo = o.demonstrators[run.key.demonstrator];
            const std::string cond = o.conditions[run.key.condition].name;
            CAPTURE(demo);
            CAPTURE(cond);
            const double v = c->get(run);
            // A side share is a ratio over dodges: undefined (an empty field) exactly when the
            // side made none in the run.
            const std::string_view n = name;
            const bool side = n.find("_side_") != std::string_view::npos;
            const bool noDodges = (n.rfind("npc_", 0) == 0 ? run.npc : run.demo).style.dodges == 0;
            if (side && noDodges) {
                CHECK(std::isnan(v));
                continue;
            }
            CHECK(std::isfinite(v));
            CHECK(v >= 0.0);
        }
    }
    std::int64_t dodges = 0;
    for (const app::RunResult& run : r.runs) {
        dodges += run.npc.style.dodges + run.demo.style.dodges;
    }
    CHECK(dodges > 50); // the side shares are mostly defined
    for (const app::RunResult& run : r.runs) {
        // Shares are shares; the two engagement views of one run mirror each other.
        CHECK(run.npc.jitter.share() <= 1.0);
        CHECK((run.npc.style.dodges == 0 || run.npc.style.shareBall() <= 1.0));
        CHECK(run.npc.ballsAtPer1000 == doctest::Approx(run.demo.throwsPer1000));
        CHECK(run.npc.throwsPer1000 == doctest::Approx(run.demo.ballsAtPer1000));
        CHECK(run.npc.meanDistance == doctest::Approx(run.demo.meanDistance));
        CHECK(run.npc.stalemates == run.demo.stalemates);
        CHECK(run.npc.imitation4 <= 1.0);
        CHECK(run.npc.imitation <= 1.0);
    }
}

TEST_CASE("experiment: --eval-against evaluates against another demonstrator after the same "
          "training") {
    app::ExperimentOptions o = smallOptions();
    o.seeds = 2;
    o.states = {agent::StateKind::Ego};
    o.demonstrators = {"keeper4"};
    o.conditions = {*app::parseCondition("mdp", 0.9)};
    const app::ExperimentResults same = app::runExperiment(o);
    o.evalAgainst = "random";
    const app::ExperimentResults other = app::runExperiment(o);
    REQUIRE(same.runs.size() == 2);
    REQUIRE(other.runs.size() == 2);
    for (std::size_t i = 0; i < 2; ++i) {
        // Training is the same; the evaluation opponent is not: the keeper holds 4 cells, the
        // random walker does not come that close on its own.
        CHECK(other.runs[i].trainDistance == same.runs[i].trainDistance);
        CHECK(other.runs[i].npc.meanDistance > same.runs[i].npc.meanDistance + 1.0);
    }
}
