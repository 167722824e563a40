#!/usr/bin/env bash
# Reproduce docs/results: the default run (all four files) and every ablation of
# docs/EXPERIMENTS.md (summary.csv only, to keep the folder small).
# Usage: docs/results/run_all.sh PATH/TO/dodgeball   (a Release build; about a minute in all)
set -euo pipefail
bin=${1:?usage: run_all.sh PATH/TO/dodgeball}
out=$(cd "$(dirname "$0")" && pwd)

"$bin" experiment -o "$out" | tee "$out/table.txt"

ablation() { # name, flags...
    local name=$1
    shift
    "$bin" experiment -q -o "$out/ablations/$name" "$@" >/dev/null
    rm -f "$out/ablations/$name"/{results.csv,timings.csv,plot.svg}
    echo "ablation $name: $*"
}
learned=(--conditions mdp,mdp-fsm,hybrid)
for l in 0 0.5 2; do
    ablation "imitation-$l" --demonstrator sidestepper --conditions mdp,hybrid --imitation "$l"
done
for s in own human both; do
    ablation "observe-$s" --conditions mdp,hybrid --observe "$s"
done
for a in auto 1 0; do
    ablation "alpha-$a" --conditions mdp,hybrid,untrained --alpha "$a"
    ablation "alpha-$a-nofallback" --conditions mdp,hybrid,untrained --alpha "$a" --no-fallback
done
for r in change tick; do
    ablation "record-$r" "${learned[@]}" --record-rule "$r"
done
for g in 4 5 6; do
    ablation "zones-$g" --conditions random,fsm,mdp,mdp-fsm,hybrid --zones "$g"
done
ablation share --state ego --conditions mdp,hybrid:0.8,hybrid:0.5,hybrid:0.2
ablation share-change --state ego --conditions mdp,hybrid:0.8,hybrid:0.5,hybrid:0.2 \
    --record-rule change
ablation paper-pure --state paper --conditions mdp,hybrid,mdp-fsm --no-fallback --alpha 1
ablation paper-pure-tick --state paper --conditions mdp,hybrid,mdp-fsm --no-fallback --alpha 1 \
    --record-rule tick
ablation ego-tick-alpha1 --state ego "${learned[@]}" --record-rule tick --alpha 1
ablation fsm-no-mistakes --conditions fsm,mdp,hybrid --fsm-mistakes 0
