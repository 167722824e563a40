/** @file Frame render time: the renderer into a plain frame buffer, no terminal. */
#include "bench_support.hpp"
#include "dodge/ui/frame_buffer.hpp"
#include "dodge/ui/renderer.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <vector>

namespace dodge::bench {

namespace {

/** A mid-match default world (25 x 15) with balls in flight, and a typical status line. */
void render(benchmark::State& state, int width, int height, bool unicode) {
    Generated& g = generated(ModelKey{true, 5});
    const core::World& world = g.world;
    ui::Hud hud;
    hud.mode = "mdp";
    hud.items = {"obs 123456", "policy 3s old", "D 0.004/0.020"};
    const ui::Renderer renderer(unicode ? ui::Glyphs::makeUnicode() : ui::Glyphs::makeAscii());
    ui::FrameBuffer buf(width, height);
    for (auto _ : state) {
        const ui::Layout layout = renderer.render(buf, world, hud);
        benchmark::DoNotOptimize(layout.fits);
        benchmark::ClobberMemory();
    }
    state.counters["cells"] = width * height;
}

double minOf(const std::vector<double>& v) {
    return *std::min_element(v.begin(), v.end());
}

} // namespace

void registerRenderBenchmarks() {
    for (const auto& [w, h] : {std::pair{80, 24}, std::pair{200, 60}}) {
        for (const bool unicode : {false, true}) {
            const std::string name = "render/" + std::to_string(w) + "x" + std::to_string(h) +
                                     (unicode ? "/unicode" : "/ascii");
            benchmark::RegisterBenchmark(name.c_str(),
                                         [=](benchmark::State& s) { render(s, w, h, unicode); })
                ->Unit(benchmark::kMicrosecond)
                ->ComputeStatistics("min", minOf);
        }
    }
}

} // namespace dodge::bench
