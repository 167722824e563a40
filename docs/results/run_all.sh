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
# Like ablation, keeping the per-seed results.csv (targets.py pairs runs by seed).
paired_run() { # name, flags...
    local name=$1
    shift
    "$bin" experiment -q -o "$out/ablations/$name" "$@" >/dev/null
    rm -f "$out/ablations/$name"/{timings.csv,plot.svg}
    echo "paired run $name: $*"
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
paired_run fsm-no-mistakes --state ego --conditions fsm,mdp,hybrid --fsm-mistakes 0
for t in 600 1800 6000 20000; do
    paired_run "curve-$t" --state ego --conditions fsm,mdp --train-ticks "$t"
done
# The movement design's parts, one at a time (docs/EXPERIMENTS.md, "Learning movement").
ablation moves-greedy --state ego --conditions mdp,hybrid --record-rule tick --policy greedy
ablation options-greedy --state ego --conditions mdp,hybrid --policy greedy
ablation moves-soft --state ego --conditions mdp,hybrid --record-rule tick
for v in 0.005 0.1; do
    ablation "value-loss-$v" --state ego --conditions mdp --value-loss "$v"
done
for b in 0 2; do
    ablation "beta-$b" --state ego --conditions mdp --imitation "$b"
done
# The engagement rules, one at a time (docs/EXPERIMENTS.md, "Engagement").
ablation line-0 --state ego --conditions mdp --reward-line 0
ablation no-return-fire --state ego --conditions mdp --no-return-fire
ablation engage-0 --state ego --conditions mdp --engage-after 0
# The difficulty before the engagement rules (the default became 0.049 for a fair first match).
ablation mistakes-0.03 --state ego --conditions mdp --mistakes 0.03
# No difficulty at all (the dynamic difficulty off with it): what the NPC does at full skill.
ablation mistakes-0 --state ego --conditions mdp --mistakes 0
# The difficulty's mistakes as random steps, at the share they were set to for a fair first
# match (0.065): the NPC before mistakes became late reactions (paired with the default by seed).
paired_run random-mistakes --state ego --conditions mdp --random-mistakes --mistakes 0.065
# Stand-offs without the chance memory (docs/EXPERIMENTS.md, "Stand-offs"), paired by seed.
paired_run chance-memory-0 --state ego --conditions mdp --chance-memory 0
# The rotation prior off, at two training lengths (paired with curve-T by seed).
for t in 1800 20000; do
    paired_run "symmetry-0-$t" --state ego --conditions mdp --train-ticks "$t" --symmetry-prior 0
done
# The two movement mechanisms of save format 1.5, one at a time (docs/EXPERIMENTS.md, "Calm movement").
ablation no-calm-style --state ego --conditions mdp --no-calm-style
ablation no-persistence --state ego --conditions mdp --no-persistence
# A reward learned from the player (issue 16), paired by seed with the fixed reward, with the
# distance keepers; and the learned reward without the soft policy's pi_player term (beta 0).
# 60 000 evaluation ticks: at 20 000 the paired hit intervals were too wide (up to +-0.015 for
# the common styles) to show a difference below the issue's 0.005 even between equal policies.
rewards=(--state ego --conditions mdp --eval-ticks 60000
    --demonstrator keeper4,keeper10,keeper14,sidestepper,kiter,charger,random,lefty,sniper,brawler,wallrunner,keyboard)
paired_run reward-fixed "${rewards[@]}"
paired_run reward-learned "${rewards[@]}" --reward learned
paired_run reward-learned-beta0 "${rewards[@]}" --reward learned --imitation 0
# The learned reward's machinery with the hand-set weights held (a prior of sd 1e-4): its form in
# cells, unlearned, against the fixed reward.
paired_run reward-learned-tight "${rewards[@]}" --reward learned --reward-prior 0.0001
# The distance each keeps from a walker that does not chase (the `random` demonstrator): the
# demonstrators themselves (against the random NPC), and the NPC trained on each, both rewards.
walker=(--state ego
    --demonstrator keeper4,keeper10,keeper14,sidestepper,kiter,charger,lefty,sniper,brawler,wallrunner,keyboard)
paired_run reward-walker-ref "${walker[@]}" --conditions random
paired_run reward-walker-fixed "${walker[@]}" --conditions mdp --eval-against random
paired_run reward-walker-learned "${walker[@]}" --conditions mdp --eval-against random --reward learned
python3 "$out/targets.py" "$out" >"$out/targets.md"
