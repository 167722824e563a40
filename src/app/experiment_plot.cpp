// The experiment's SVG plot: hit rate and stuck index per condition and state, with 95% CIs.
#include "dodge/app/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace dodge::app {

namespace {

constexpr double kPanelW = 300;
constexpr double kPanelH = 220;
constexpr double kLeft = 80; // room for the y-axis label and ticks
constexpr double kGapX = 40;
constexpr double kTop = 116;   // title, subtitle, legend and panel titles
constexpr double kGapY = 96;   // room for the rotated condition labels
constexpr double kBottom = 96; // the last row's condition labels and the footnote

constexpr std::array<const char*, 4> kColours{"#d9782d", "#2f6db5", "#5a9e4b", "#8e5ab5"};

std::string escape(std::string_view s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

/** A "nice" tick step (1, 2 or 5 x 10^k) giving about `ticks` intervals up to `max`. */
double niceStep(double max, int ticks) {
    if (!(max > 0)) {
        return 0.1;
    }
    const double raw = max / ticks;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 2.5 ? 2.5 : f <= 5 ? 5 : 10) * mag;
}

struct Row {
    const char* metric;
    const char* label;
};

} // namespace

std::string plotSvg(const ExperimentOptions& o, const ExperimentResults& r) {
    static constexpr std::array<Row, 2> kRows{{{"npc_hit_rate", "NPC hits per ball thrown at it"},
                                               {"stuck_index", "stuck index (A→B→A share)"}}};
    const std::size_t nd = std::max<std::size_t>(1, o.demonstrators.size());
    const std::size_t nc = std::max<std::size_t>(1, o.conditions.size());
    const std::size_t ns = std::max<std::size_t>(1, o.states.size());
    const double width = kLeft + static_cast<double>(nd) * (kPanelW + kGapX);
    const double height = kTop + 2 * kPanelH + kGapY + kBottom;

    const MetricColumn* cols[2] = {nullptr, nullptr};
    for (const MetricColumn& c : metricColumns()) {
        for (std::size_t i = 0; i < 2; ++i) {
            if (std::string_view(c.name) == kRows[i].metric) {
                cols[i] = &c;
            }
        }
    }

    std::string svg = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
        "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"DejaVu Sans, Helvetica, Arial, "
        "sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        width,
        height);
    svg += fmt::format("<text x=\"{:.0f}\" y=\"28\" font-size=\"18\" font-weight=\"bold\">"
                       "Dodgeball NPC: {} seeds, {} training + {} evaluation ticks per run"
                       "</text>\n",
                       kLeft,
                       o.seeds,
                       o.trainTicks,
                       o.evalTicks);
    svg += fmt::format("<text x=\"{:.0f}\" y=\"48\" font-size=\"12\" fill=\"#444\">Bars: mean "
                       "over seeds; whiskers: 95% confidence interval (t). Columns: the "
                       "demonstrator playing the human's side.</text>\n",
                       kLeft);
    // Legend.
    double lx = kLeft;
    for (std::size_t s = 0; s < o.states.size(); ++s) {
        const std::string label =
            fmt::format("state {}{}",
                        agent::stateKindName(o.states[s]),
                        o.states[s] == agent::StateKind::Paper ? ": the paper's (zones, threat)"
                                                               : ": ours (egocentric, two-level)");
        svg += fmt::format("<rect x=\"{:.0f}\" y=\"62\" width=\"14\" height=\"14\" fill=\"{}\"/>"
                           "<text x=\"{:.0f}\" y=\"74\" font-size=\"13\">{}</text>\n",
                           lx,
                           kColours[s % kColours.size()],
                           lx + 20,
                           escape(label));
        lx += 40 + 7.5 * static_cast<double>(label.size());
    }

    for (std::size_t row = 0; row < 2; ++row) {
        if (cols[row] == nullptr) {
            continue;
        }
        // One y-scale per row, shared by the demonstrators' panels.
        double top = 0;
        for (std::size_t d = 0; d < o.demonstrators.size(); ++d) {
            for (std::size_t c = 0; c < o.conditions.size(); ++c) {
                for (std::size_t s = 0; s < o.states.size(); ++s) {
                    const auto m = agent::metrics::meanCi(columnValues(r, *cols[row], s, c, d));
                    if (m.n > 0) {
                        top = std::max(top, m.mean + (std::isnan(m.half) ? 0 : m.half));
                    }
                }
            }
        }
        // Both metrics are shares: an axis past 1 would only show whiskers of nothing.
        top = std::min(top, 1.0);
        const double step = niceStep(top > 0 ? top : 1, 5);
        const double ymax = std::min(1.0, std::max(step, std::ceil(top / step - 1e-9) * step));
        const double y0 = kTop + static_cast<double>(row) * (kPanelH + kGapY);
        const auto yOf = [&](double v) { return y0 + kPanelH - v / ymax * kPanelH; };

        // Rotated y-axis label, left of the first panel.
        svg += fmt::format("<text transform=\"translate({:.0f},{:.1f}) rotate(-90)\" "
                           "text-anchor=\"middle\" font-size=\"13\">{}</text>\n",
                           22.0,
                           y0 + kPanelH / 2,
                           escape(kRows[row].label));

        for (std::size_t d = 0; d < o.demonstrators.size(); ++d) {
            const double x0 = kLeft + static_cast<double>(d) * (kPanelW + kGapX);
            svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" "
                               "font-size=\"14\" font-weight=\"bold\">vs {}</text>\n",
                               x0 + kPanelW / 2,
                               y0 - 8,
                               escape(o.demonstrators[d]));
            // Grid and y ticks.
            for (double v = 0; v <= ymax + step * 1e-6; v += step) {
                const double y = yOf(v);
                svg += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" "
                                   "y2=\"{:.1f}\" stroke=\"#ddd\"/>\n",
                                   x0,
                                   y,
                                   x0 + kPanelW,
                                   y);
                svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\" "
                                   "font-size=\"11\">{:g}</text>\n",
                                   x0 - 4,
                                   y + 4,
                                   std::round(v / step) * step);
            }
            svg += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" "
                               "height=\"{:.1f}\" fill=\"none\" stroke=\"#333\"/>\n",
                               x0,
                               y0,
                               kPanelW,
                               kPanelH);
            const double catW = kPanelW / static_cast<double>(nc);
            const double barW = std::min(22.0, catW * 0.8 / static_cast<double>(ns));
            for (std::size_t c = 0; c < o.conditions.size(); ++c) {
                const double cx = x0 + (static_cast<double>(c) + 0.5) * catW;
                svg += fmt::format("<text transform=\"translate({:.1f},{:.1f}) rotate(-40)\" "
                                   "text-anchor=\"end\" font-size=\"12\">{}</text>\n",
                                   cx + 4,
                                   y0 + kPanelH + 14,
                                   escape(o.conditions[c].name));
                for (std::size_t s = 0; s < o.states.size(); ++s) {
                    const auto m = agent::metrics::meanCi(columnValues(r, *cols[row], s, c, d));
                    if (m.n == 0) {
                        continue;
                    }
                    const double bx =
                        cx + (static_cast<double>(s) - static_cast<double>(ns - 1) / 2) * barW;
                    const double yTop = yOf(m.mean);
                    svg += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" "
                                       "height=\"{:.1f}\" fill=\"{}\"><title>{} {} vs {}: "
                                       "{:.4f}</title></rect>\n",
                                       bx - barW / 2,
                                       yTop,
                                       barW,
                                       y0 + kPanelH - yTop,
                                       kColours[s % kColours.size()],
                                       agent::stateKindName(o.states[s]),
                                       escape(o.conditions[c].name),
                                       escape(o.demonstrators[d]),
                                       m.mean);
                    if (!std::isnan(m.half) && m.half > 0) {
                        const double lo = yOf(std::max(0.0, m.mean - m.half));
                        const double hi = yOf(std::min(ymax, m.mean + m.half));
                        svg += fmt::format(
                            "<path d=\"M{0:.1f},{1:.1f}V{2:.1f}M{3:.1f},{1:.1f}H{4:.1f}"
                            "M{3:.1f},{2:.1f}H{4:.1f}\" stroke=\"#111\" stroke-width=\"1.2\" "
                            "fill=\"none\"/>\n",
                            bx,
                            lo,
                            hi,
                            bx - barW / 4,
                            bx + barW / 4);
                    }
                }
            }
        }
    }
    svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" font-size=\"11\" fill=\"#444\">"
                       "random: uniform moves; fsm: the training FSM; mdp: MDP steering; "
                       "mdp-fsm: MDP goal zones, FSM steering; hybrid: MDP steers with "
                       "probability p; untrained: the mdp NPC with zero observations.</text>\n",
                       kLeft,
                       height - 14);
    svg += "</svg>\n";
    return svg;
}

} // namespace dodge::app
