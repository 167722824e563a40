#!/usr/bin/env python3
"""Print the Markdown tables of docs/EXPERIMENTS.md from the CSVs in docs/results.

Usage: docs/results/make_tables.py [DIR]   (DIR defaults to this script's folder)
Each table is preceded by a '<!-- table: NAME -->' line so it can be found and replaced.
"""
import csv
import math
import os
import sys

HERE = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
# The demonstrators in the order of summary.csv (filled in by main()).
DEMOS = []


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cell(row, metric, digits=None):
    m, c = row.get(metric + "_mean", ""), row.get(metric + "_ci", "")
    if m == "":
        return "–"
    m = float(m)
    if digits is None:
        digits = 4 if abs(m) < 0.1 else 3
    if metric in ("observations", "zone_pairs", "ego_pairs", "zone_sweeps", "ego_sweeps"):
        return f"{m:.0f}"
    if c == "" or math.isnan(float(c)):
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} ± {float(c):.{digits}f}"


def find(rows, state, cond, demo):
    for r in rows:
        if r["state"] == state and r["condition"] == cond and r["demonstrator"] == demo:
            return r
    return None


def by_demo(rows, metric, title):
    conds = []
    for r in rows:
        if r["condition"] not in conds:
            conds.append(r["condition"])
    states = []
    for r in rows:
        if r["state"] not in states:
            states.append(r["state"])
    print(f"<!-- table: {title} -->")
    print("| state | condition | " + " | ".join(f"vs {d}" for d in DEMOS) + " |")
    print("|---|---|" + "---|" * len(DEMOS))
    # Conditions that never consult the learner give identical rows under both encoders (the
    # seeds do not depend on the encoder): print those once.
    def cells(s, c):
        return [cell(find(rows, s, c, d), metric) if find(rows, s, c, d) else "–" for d in DEMOS]

    shared = [c for c in conds if len({tuple(cells(s, c)) for s in states}) == 1]
    for c in shared:
        print(f"| {' = '.join(states)} | {c} | " + " | ".join(cells(states[0], c)) + " |")
    for s in states:
        for c in conds:
            if c not in shared:
                print(f"| {s} | {c} | " + " | ".join(cells(s, c)) + " |")
    print()


def detail(rows, demo, metrics, title, conds=None, states=None):
    print(f"<!-- table: {title} -->")
    print("| state | condition | " + " | ".join(h for _, h in metrics) + " |")
    print("|---|---|" + "---|" * len(metrics))
    for r in rows:
        if r["demonstrator"] != demo:
            continue
        if conds and r["condition"] not in conds:
            continue
        if states and r["state"] not in states:
            continue
        print(f"| {r['state']} | {r['condition']} | " +
              " | ".join(cell(r, m) for m, _ in metrics) + " |")
    print()


def demo_own(rows, metrics, title, cond="fsm"):
    """The demonstrators' own figures, as measured against the `cond` NPC (first state)."""
    print(f"<!-- table: {title} -->")
    print("| demonstrator | " + " | ".join(h for _, h in metrics) + " |")
    print("|---|" + "---|" * len(metrics))
    state = rows[0]["state"] if rows else ""
    for d in DEMOS:
        r = find(rows, state, cond, d)
        if r is None:
            continue
        print(f"| {d} | " + " | ".join(cell(r, m) for m, _ in metrics) + " |")
    print()


def ablation(variants, demos, conds, metrics, title, states=("paper", "ego")):
    """variants: (label, folder under ablations/[, only this state])."""
    print(f"<!-- table: {title} -->")
    print("| variant | state | condition | demonstrator | " +
          " | ".join(h for _, h in metrics) + " |")
    print("|---|---|---|---|" + "---|" * len(metrics))
    for v in variants:
        label, folder = v[0], v[1]
        rows = load(os.path.join(HERE, "ablations", folder, "summary.csv"))
        for s in (v[2],) if len(v) > 2 else states:
            for d in demos:
                for c in conds:
                    r = find(rows, s, c, d)
                    if r is None:
                        continue
                    print(f"| {label} | {s} | {c} | {d} | " +
                          " | ".join(cell(r, m) for m, _ in metrics) + " |")
    print()


def main():
    rows = load(os.path.join(HERE, "summary.csv"))
    for r in rows:
        if r["demonstrator"] not in DEMOS:
            DEMOS.append(r["demonstrator"])
    by_demo(rows, "npc_hit_rate", "hit-rate")
    by_demo(rows, "stuck_index", "stuck-index")
    by_demo(rows, "cell_coverage", "cell-coverage")
    detail(rows, "sidestepper",
           [("dodge_rate", "dodge rate"), ("npc_hits_per_1000", "hits / 1000 ticks"),
            ("two_zone_share", "two-zone share"), ("imitation_jsd", "imitation JSD"),
            ("npc_style_share", "style share (NPC)"), ("demo_style_share", "style (demo)"),
            ("distance_dev", "mean abs(d - 8)"), ("policy_share", "policy share")],
           "sidestepper-detail")
    # Movement, engagement, style and distance (issues 11 and 16); empty cells for older CSVs.
    by_demo(rows, "npc_jitter", "jitter")
    by_demo(rows, "npc_balls_at_per_1000", "balls-faced")
    by_demo(rows, "npc_throws_per_1000", "balls-thrown")
    by_demo(rows, "stalemates", "stalemates")
    by_demo(rows, "imitation_jsd", "imitation-jsd")
    by_demo(rows, "npc_side_ball", "side-ball")
    by_demo(rows, "npc_side_compass", "side-compass")
    by_demo(rows, "mean_distance", "mean-distance")
    demo_own(rows, [("demo_train_distance", "distance kept (training)"),
                    ("demo_stand_share", "standing"), ("demo_jitter", "jitter"),
                    ("demo_stuck_index", "stuck"), ("demo_cell_coverage", "cells"),
                    ("demo_throws_per_1000", "throws / 1000"),
                    ("demo_side_compass", "side (compass)"), ("demo_side_ball", "side (ball)")],
             "demonstrators")
    detail(rows, "sidestepper",
           [("observations", "observations"), ("zone_pairs", "zone (s,a) pairs"),
            ("ego_pairs", "ego (s,a) pairs"), ("zone_sweeps", "zone sweeps"),
            ("ego_sweeps", "ego sweeps")],
           "training-cost", conds=["mdp"])

    hit = ("npc_hit_rate", "hits / ball")
    move = [("stuck_index", "stuck"), ("two_zone_share", "two-zone"),
            ("cell_coverage", "cells")]
    two = ["sidestepper", "kiter"]
    ablation([("λ = 0", "imitation-0"), ("λ = 0.5", "imitation-0.5"), ("λ = 2", "imitation-2")],
             ["sidestepper"], ["mdp", "hybrid"],
             [hit, ("npc_style_share", "style share (NPC)"),
              ("demo_style_share", "style (demo)"), ("npc_dodges", "NPC sidesteps"),
              ("imitation_jsd", "imitation JSD")], "imitation")
    ablation([("own", "observe-own"), ("human", "observe-human"), ("both", "observe-both")],
             two, ["mdp", "hybrid"], [hit, ("dodge_rate", "dodge rate"),
                                      ("observations", "observations")], "observe")
    ablation([("auto, fallback", "alpha-auto"), ("1, fallback", "alpha-1"),
              ("0, fallback", "alpha-0"), ("auto, none", "alpha-auto-nofallback"),
              ("1, none (paper)", "alpha-1-nofallback"), ("0, none", "alpha-0-nofallback")],
             two, ["mdp", "untrained"], [hit] + move, "prior")
    ablation([("change", "record-change"), ("tick", "record-tick")], DEMOS,
             ["mdp", "hybrid"], [hit] + move, "record-rule")
    ablation([("G = 4", "zones-4"), ("G = 5", "zones-5"), ("G = 6", "zones-6")], two,
             ["random", "fsm", "mdp", "hybrid"], [hit] + move, "zones")
    ablation([("change", "share-change"), ("tick (default)", "share")], two,
             ["mdp", "hybrid:0.8", "hybrid:0.5", "hybrid:0.2"], [hit] + move, "share",
             states=("ego",))
    ablation([("paper's design (pure)", "paper-pure"),
              ("paper's design, tick", "paper-pure-tick"),
              ("ours, zone change (old default)", "record-change", "ego"),
              ("ours, default (zone tick)", "record-tick", "ego"),
              ("ours, default + α = 1", "ego-tick-alpha1", "ego")],
             DEMOS, ["mdp", "hybrid"], [hit] + move, "improvement")
    ablation([("FSM mistakes 0", "fsm-no-mistakes")], two, ["fsm", "mdp", "hybrid"],
             [hit, ("dodge_rate", "dodge rate")] + move, "fsm-no-mistakes")


if __name__ == "__main__":
    main()
