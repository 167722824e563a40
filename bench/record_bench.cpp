/** @file Recording observations: Experience::record on a stream of real transitions. */
#include "bench_support.hpp"
#include "dodge/agent/simulation.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <map>
#include <vector>

namespace dodge::bench {

namespace {

struct Stream {
    std::size_t S = 0;
    std::vector<agent::JournalEntry> transitions;
};

/** The transitions one level recorded over 200 000 more ticks of training play. */
const Stream& stream(ModelKey key) {
    static std::map<std::pair<bool, int>, Stream> cache;
    Stream& st = cache[{key.ego, key.G}];
    if (st.transitions.empty()) {
        Generated& g = generated(key);
        std::vector<agent::JournalEntry> journal;
        g.level().setJournal(&journal, 0);
        agent::play(g.world, *g.player, *g.npc, g.npc.get(), 200'000);
        g.level().setJournal(nullptr, 0);
        for (const agent::JournalEntry& e : journal) {
            if (e.kind == agent::JournalEntry::Kind::Transition) {
                st.transitions.push_back(e);
            }
        }
        st.S = static_cast<std::size_t>(g.states());
    }
    return st;
}

/** Steady state: the stream again and again into one experience (every successor seen). */
void recordSteady(benchmark::State& state, ModelKey key) {
    const Stream& st = stream(key);
    learning::Experience e(st.S, 4);
    for (auto _ : state) {
        for (const agent::JournalEntry& t : st.transitions) {
            e.record(t.s, t.a, t.s1, t.value);
        }
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(st.transitions.size()));
    state.counters["distinct"] = static_cast<double>(e.distinctTransitions());
}

/** From empty: includes the first sighting (an allocation) of every distinct transition. */
void recordFresh(benchmark::State& state, ModelKey key) {
    const Stream& st = stream(key);
    for (auto _ : state) {
        learning::Experience e(st.S, 4);
        for (const agent::JournalEntry& t : st.transitions) {
            e.record(t.s, t.a, t.s1, t.value);
        }
        benchmark::DoNotOptimize(e.recordCount());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(st.transitions.size()));
}

double minOf(const std::vector<double>& v) {
    return *std::min_element(v.begin(), v.end());
}

} // namespace

void registerRecordBenchmarks() {
    for (const ModelKey key : {ModelKey{true, 5}, ModelKey{false, 5}, ModelKey{false, 12}}) {
        benchmark::RegisterBenchmark(("record/steady/" + generatedName(key)).c_str(),
                                     [key](benchmark::State& s) { recordSteady(s, key); })
            ->Unit(benchmark::kMillisecond)
            ->ComputeStatistics("min", minOf);
        benchmark::RegisterBenchmark(("record/from-empty/" + generatedName(key)).c_str(),
                                     [key](benchmark::State& s) { recordFresh(s, key); })
            ->Unit(benchmark::kMillisecond)
            ->ComputeStatistics("min", minOf);
    }
}

} // namespace dodge::bench
