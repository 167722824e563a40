// Experiment output: the metric columns, results/summary/timings CSV, the stdout table, files.
#include "dodge/app/experiment.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <ostream>

namespace dodge::app {

namespace {

template <typename T>
double num(T v) {
    return static_cast<double>(v);
}

const std::vector<MetricColumn> kColumns{
    {"ticks", true, false, [](const RunResult& r) { return num(r.npc.ticks); }},
    {"balls_at_npc", true, true, [](const RunResult& r) { return num(r.npc.ballsAt); }},
    {"npc_hits", true, true, [](const RunResult& r) { return num(r.npc.hits); }},
    {"npc_hit_rate", false, true, [](const RunResult& r) { return r.npc.hitRate; }},
    {"npc_hits_per_1000", false, true, [](const RunResult& r) { return r.npc.hitsPer1000; }},
    {"npc_throws", true, true, [](const RunResult& r) { return num(r.npc.throws); }},
    {"demo_hit_rate", false, true, [](const RunResult& r) { return r.npc.opponentHitRate; }},
    {"near_balls", true, true, [](const RunResult& r) { return num(r.npc.dodges.near); }},
    {"dodge_rate", false, true, [](const RunResult& r) { return r.npc.dodges.rate(); }},
    {"zone_changes", true, true, [](const RunResult& r) { return num(r.npc.stuck.changes); }},
    {"stuck_index", false, true, [](const RunResult& r) { return r.npc.stuck.index(); }},
    {"cell_coverage", false, true, [](const RunResult& r) { return r.npc.cellCoverage; }},
    {"zone_coverage", false, true, [](const RunResult& r) { return r.npc.zoneCoverage; }},
    {"two_zone_share", false, true, [](const RunResult& r) { return r.npc.twoZoneShare; }},
    {"imitation_jsd", false, true, [](const RunResult& r) { return r.npc.imitation; }},
    {"npc_dodges", true, true, [](const RunResult& r) { return num(r.npc.style.dodges); }},
    {"npc_style_share", false, true, [](const RunResult& r) { return r.npc.style.share(); }},
    {"demo_dodges", true, true, [](const RunResult& r) { return num(r.npc.opponentStyle.dodges); }},
    {"demo_style_share",
     false,
     true,
     [](const RunResult& r) { return r.npc.opponentStyle.share(); }},
    {"distance_dev", false, true, [](const RunResult& r) { return r.npc.distanceDeviation; }},
    {"demo_stuck_index", false, true, [](const RunResult& r) { return r.demo.stuck.index(); }},
    {"demo_two_zone_share", false, true, [](const RunResult& r) { return r.demo.twoZoneShare; }},
    {"demo_cell_coverage", false, true, [](const RunResult& r) { return r.demo.cellCoverage; }},
    {"policy_share", false, true, [](const RunResult& r) { return r.policyShare; }},
    // Movement, engagement and style of both sides (metrics.hpp has the definitions).
    {"npc_jitter", false, true, [](const RunResult& r) { return r.npc.jitter.share(); }},
    {"demo_jitter", false, true, [](const RunResult& r) { return r.demo.jitter.share(); }},
    {"npc_balls_at_per_1000", false, true, [](const RunResult& r) { return r.npc.ballsAtPer1000; }},
    {"npc_throws_per_1000", false, true, [](const RunResult& r) { return r.npc.throwsPer1000; }},
    {"demo_balls_at_per_1000",
     false,
     true,
     [](const RunResult& r) { return r.demo.ballsAtPer1000; }},
    {"demo_throws_per_1000", false, true, [](const RunResult& r) { return r.demo.throwsPer1000; }},
    {"stalemates", true, true, [](const RunResult& r) { return num(r.npc.stalemates); }},
    {"npc_side_compass", false, true, [](const RunResult& r) { return r.npc.style.share(); }},
    {"npc_side_ball", false, true, [](const RunResult& r) { return r.npc.style.shareBall(); }},
    {"demo_side_compass", false, true, [](const RunResult& r) { return r.demo.style.share(); }},
    {"demo_side_ball", false, true, [](const RunResult& r) { return r.demo.style.shareBall(); }},
    {"imitation_jsd4", false, true, [](const RunResult& r) { return r.npc.imitation4; }},
    {"mean_distance", false, true, [](const RunResult& r) { return r.npc.meanDistance; }},
    {"demo_train_distance", false, true, [](const RunResult& r) { return r.trainDistance; }},
    {"demo_stand_share", false, true, [](const RunResult& r) { return r.demo.standShare; }},
    {"npc_stand_share", false, true, [](const RunResult& r) { return r.npc.standShare; }},
    {"observations", true, true, [](const RunResult& r) { return num(r.cost.observations); }},
    {"zone_pairs", true, true, [](const RunResult& r) { return num(r.cost.zonePairs); }},
    {"ego_pairs", true, true, [](const RunResult& r) { return num(r.cost.egoPairs); }},
    {"zone_sweeps", true, true, [](const RunResult& r) { return num(r.cost.zoneSweeps); }},
    {"ego_sweeps", true, true, [](const RunResult& r) { return num(r.cost.egoSweeps); }},
};

std::string fmtValue(double v, bool integer) {
    if (std::isnan(v)) {
        return "";
    }
    if (integer) {
        return fmt::format("{:.0f}", v);
    }
    return fmt::format("{:.6f}", v);
}

/** The learner settings every row carries, so summaries of ablations can be concatenated. */
std::string configHeader() {
    return "zones,alpha,imitation,observe,zone_record,ego_record,fallback,fsm_mistakes,"
           "train_ticks,eval_ticks";
}
std::string configFields(const ExperimentOptions& o, agent::StateKind state) {
    agent::AgentConfig a = o.agent; // as the runs of this state see it (the zone record rule)
    a.state = state;
    return fmt::format("{},{},{:g},{},{},{},{},{:g},{},{}",
                       a.zones,
                       a.alpha ? fmt::format("{:g}", *a.alpha) : std::string("auto"),
                       a.imitationWeight(),
                       agent::sourceName(a.source),
                       agent::recordRuleName(a.zoneRecordRule()),
                       agent::recordRuleName(a.egoRecord),
                       a.fallback ? "on" : "off",
                       a.fsm.mistakeRate,
                       o.trainTicks,
                       o.evalTicks);
}

std::string_view stateName(const ExperimentOptions& o, std::size_t s) {
    return agent::stateKindName(o.states[s]);
}

const MetricColumn& column(std::string_view name) {
    for (const MetricColumn& c : kColumns) {
        if (name == c.name) {
            return c;
        }
    }
    return kColumns.front();
}

std::string cell(const ExperimentResults& r,
                 std::string_view name,
                 std::size_t s,
                 std::size_t c,
                 std::size_t d,
                 int width) {
    const std::vector<double> v = columnValues(r, column(name), s, c, d);
    const agent::metrics::MeanCi m = agent::metrics::meanCi(v);
    std::string text;
    if (m.n == 0) {
        text = "-";
    } else if (std::isnan(m.half)) {
        text = fmt::format("{:.3f}", m.mean);
    } else if (std::fabs(m.mean) < 0.1 && m.half < 0.1) {
        text = fmt::format("{:.4f}±{:.4f}", m.mean, m.half);
    } else {
        text = fmt::format("{:.3f}±{:.3f}", m.mean, m.half);
    }
    // "±" is two bytes but one column: pad by display width.
    const int display = static_cast<int>(text.size()) - (text.find("±") != std::string::npos);
    return text + std::string(static_cast<std::size_t>(std::max(1, width - display)), ' ');
}

bool writeFile(const std::filesystem::path& p, const std::string& text, std::ostream& err) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
        err << "dodgeball: cannot write '" << p.string() << "'\n";
        return false;
    }
    return true;
}

} // namespace

const std::vector<MetricColumn>& metricColumns() {
    return kColumns;
}

std::vector<double> columnValues(const ExperimentResults& r,
                                 const MetricColumn& c,
                                 std::size_t state,
                                 std::size_t condition,
                                 std::size_t demonstrator) {
    std::vector<double> v;
    for (const RunResult& run : r.runs) {
        if (run.key.state == state && run.key.condition == condition &&
            run.key.demonstrator == demonstrator) {
            v.push_back(c.get(run));
        }
    }
    return v;
}

std::string resultsCsv(const ExperimentOptions& o, const ExperimentResults& r) {
    std::string out = "state,condition,demonstrator,seed,game_seed," + configHeader();
    for (const MetricColumn& c : kColumns) {
        out += ',';
        out += c.name;
    }
    out += '\n';
    for (const RunResult& run : r.runs) {
        out += fmt::format("{},{},{},{},{},{}",
                           stateName(o, run.key.state),
                           o.conditions[run.key.condition].name,
                           o.demonstrators[run.key.demonstrator],
                           run.key.seed,
                           run.gameSeed,
                           configFields(o, o.states[run.key.state]));
        for (const MetricColumn& c : kColumns) {
            out += ',';
            out += fmtValue(c.get(run), c.integer);
        }
        out += '\n';
    }
    return out;
}

std::string summaryCsv(const ExperimentOptions& o, const ExperimentResults& r) {
    std::string out = "state,condition,demonstrator,n," + configHeader();
    for (const MetricColumn& c : kColumns) {
        if (c.summarized) {
            out += fmt::format(",{0}_mean,{0}_ci", c.name);
        }
    }
    out += '\n';
    for (std::size_t s = 0; s < o.states.size(); ++s) {
        const std::string cfg = configFields(o, o.states[s]);
        for (std::size_t c = 0; c < o.conditions.size(); ++c) {
            for (std::size_t d = 0; d < o.demonstrators.size(); ++d) {
                out += fmt::format("{},{},{},{},{}",
                                   stateName(o, s),
                                   o.conditions[c].name,
                                   o.demonstrators[d],
                                   o.seeds,
                                   cfg);
                for (const MetricColumn& col : kColumns) {
                    if (!col.summarized) {
                        continue;
                    }
                    const auto m = agent::metrics::meanCi(columnValues(r, col, s, c, d));
                    out += ',' + fmtValue(m.mean, false) + ',' + fmtValue(m.half, false);
                }
                out += '\n';
            }
        }
    }
    return out;
}

std::string timingsCsv(const ExperimentOptions& o, const ExperimentResults& r) {
    std::string out = "state,demonstrator,seed,phase,ms\n";
    for (const TimingRow& t : r.timings) {
        out += fmt::format("{},{},{},{},{:.3f}\n",
                           stateName(o, t.state),
                           o.demonstrators[t.demonstrator],
                           t.seed,
                           t.phase,
                           t.ms);
    }
    out += fmt::format("all,all,0,total(jobs={}),{:.3f}\n", r.jobs, r.wallMs);
    return out;
}

std::string resultTable(const ExperimentOptions& o, const ExperimentResults& r) {
    struct Col {
        const char* metric;
        const char* title;
        int width;
    };
    static constexpr std::array<Col, 15> kCols{{{"npc_hit_rate", "hit/ball", 16},
                                                {"dodge_rate", "dodge", 14},
                                                {"stuck_index", "stuck", 14},
                                                {"two_zone_share", "2-zone", 14},
                                                {"cell_coverage", "cells", 14},
                                                {"imitation_jsd", "JSD", 16},
                                                {"npc_style_share", "style", 14},
                                                {"demo_style_share", "demo style", 14},
                                                {"distance_dev", "|d-safe|", 14},
                                                {"npc_jitter", "jitter", 14},
                                                {"npc_balls_at_per_1000", "faced/1k", 14},
                                                {"stalemates", "stale", 14},
                                                {"imitation_jsd4", "JSD4", 16},
                                                {"mean_distance", "dist", 14},
                                                {"policy_share", "policy", 0}}};
    std::string out = fmt::format(
        "dodgeball experiment: {} seeds x {} train + {} eval ticks; mean ± 95% CI (t, n-1 df)\n",
        o.seeds,
        o.trainTicks,
        o.evalTicks);
    out += fmt::format("{:<6}{:<12}{:<13}", "state", "condition", "demonstr.");
    for (const Col& c : kCols) {
        out += fmt::format("{:<{}}", c.title, c.width);
    }
    out += '\n';
    for (std::size_t s = 0; s < o.states.size(); ++s) {
        for (std::size_t d = 0; d < o.demonstrators.size(); ++d) {
            for (std::size_t c = 0; c < o.conditions.size(); ++c) {
                out += fmt::format(
                    "{:<6}{:<12}{:<13}", stateName(o, s), o.conditions[c].name, o.demonstrators[d]);
                for (const Col& col : kCols) {
                    out += cell(r, col.metric, s, c, d, col.width);
                }
                while (!out.empty() && out.back() == ' ') {
                    out.pop_back();
                }
                out += '\n';
            }
        }
    }
    return out;
}

int runExperimentCommand(const ExperimentOptions& o,
                         const std::string& outDir,
                         bool quiet,
                         std::ostream& out,
                         std::ostream& err) {
    const ExperimentResults r = runExperiment(o);
    std::error_code ec;
    const std::filesystem::path dir(outDir);
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        err << "dodgeball: cannot create '" << outDir << "': " << ec.message() << "\n";
        return 2;
    }
    if (!writeFile(dir / "results.csv", resultsCsv(o, r), err) ||
        !writeFile(dir / "summary.csv", summaryCsv(o, r), err) ||
        !writeFile(dir / "timings.csv", timingsCsv(o, r), err) ||
        !writeFile(dir / "plot.svg", plotSvg(o, r), err)) {
        return 2;
    }
    if (!quiet) {
        out << resultTable(o, r);
    }
    out << fmt::format("{} runs on {} jobs in {:.1f} s; wrote {}/results.csv, summary.csv, "
                       "timings.csv, plot.svg\n",
                       r.runs.size(),
                       r.jobs,
                       r.wallMs / 1000.0,
                       outDir);
    return 0;
}

} // namespace dodge::app
