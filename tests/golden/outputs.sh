#!/usr/bin/env bash
# Golden outputs: ten flag sets, each run headless with --save and --record; then the recording
# is replayed, and the save is read back by `save info`, `mdp export` (zone level) and, for the
# ego state, `mdp export --level ego`. Every output is hashed (SHA-256) and compared with
# tests/data/golden/outputs.sha256, so a refactor that changes a save, a recording, the headless
# JSON or an export by one byte fails here and says which.
#
#   bash tests/golden/outputs.sh BUILD/dodgeball            check (CTest: golden.outputs)
#   bash tests/golden/outputs.sh BUILD/dodgeball --update   rewrite the hash file (a change of
#                                                           behaviour you mean: say so in the commit)
#
# Only what depends on the build or the clock is masked: the version string, and the save info
# rows `save` (file size: the save stores solve times, so its deflated size varies), `written by`,
# `format`, `created`, `updated`.
set -euo pipefail
bin=${1:?usage: outputs.sh PATH_TO_dodgeball [--update]}
mode=${2:-check}
here=$(cd "$(dirname "$0")" && pwd)
golden="$here/../data/golden/outputs.sha256"
scripts="$here/../data/scripts"
work=$(mktemp -d "${TMPDIR:-/tmp}/dodge-golden.XXXXXX")
trap 'rm -rf "$work"' EXIT
version=$("$bin" --version | awk '{print $2}')

mask() { sed -e "s/$version/VERSION/g"; }

declare -a names sets
add() { names+=("$1"); sets+=("$2"); }
add defaults      "--player sidestepper --ticks 2500 --train-ticks 800"
add paper         "--state paper --zones 4 --mode mdp-fsm --player kiter --ticks 3000 --train-ticks 1000"
add rules         "--arena 40x20 --obstacles 12 --seed 7 --cooldown 5 --ball-speed 3 --player charger --ticks 2000 --train-ticks 700"
add small-hybrid  "--arena 12x8 --obstacles 0 --score-limit 3 --time-limit 400 --mode hybrid --mdp-share 0.5 --player random --ticks 2000 --train-ticks 600"
add prior-greedy  "--alpha 0.5 --gamma 0.9 --imitation 2 --policy greedy --player lefty --ticks 2500 --train-ticks 900"
add records-fade  "--record-rule tick --ego-record-rule change --observe own --half-life 500 --player sniper --ticks 2500 --train-ticks 900"
add opp-rewards   "--ego-opponent --reward-hit -2 --reward-near -0.5 --reward-distance 0.2 --player brawler --ticks 2500 --train-ticks 900 --seed 11"
add play-knobs    "--mistakes 0.2 --confidence 1 --replan 5 --hold-ticks 4 --value-loss 0.1 --tps 20 --player wallrunner --ticks 2500 --train-ticks 900"
add paper-pure    "--state paper --zones 5 --no-fallback --epsilon 1e-4 --record-rule change --player keyboard --ticks 3000 --train-ticks 1200 --seed 3"
add script        "--script $scripts/dodge_and_throw.txt --ticks 1500 --train-ticks 500 --observe human"

out="$work/hashes"
: > "$out"
for i in "${!names[@]}"; do
    n=${names[$i]}
    d="$work/$n"
    mkdir -p "$d"
    # shellcheck disable=SC2086  # the flag sets split on spaces on purpose
    "$bin" --headless ${sets[$i]} --save "$d/s.dbsave" --record "$d/rec.txt" 2> "$d/err" |
        mask > "$d/headless.json"
    mask < "$d/rec.txt" > "$d/recording.txt"
    "$bin" --headless --script "$d/rec.txt" 2> /dev/null | mask > "$d/replay.json"
    "$bin" save info "$d/s.dbsave" |
        grep -Ev '^(save|format|written by|created|updated) ' | mask > "$d/info.txt"
    "$bin" mdp export --save "$d/s.dbsave" 2> /dev/null | mask > "$d/export-zone.mdp"
    if "$bin" mdp export --save "$d/s.dbsave" --level ego > "$d/ego.raw" 2> /dev/null; then
        mask < "$d/ego.raw" > "$d/export-ego.mdp"
    fi
    if [[ ! -s "$d/headless.json" || ! -s "$d/info.txt" || ! -s "$d/export-zone.mdp" ]]; then
        echo "FAIL: flag set $n produced no output:" >&2
        cat "$d/err" >&2
        exit 1
    fi
    rm -f "$d"/ego.raw "$d"/rec.txt "$d"/s.dbsave* "$d"/err
    (cd "$work" && find "$n" -type f | LC_ALL=C sort | xargs sha256sum) >> "$out"
done

if [[ "$mode" == "--update" ]]; then
    cp "$out" "$golden"
    echo "wrote $golden ($(wc -l < "$golden") hashes)"
    exit 0
fi
if ! diff -u "$golden" "$out"; then
    echo "FAIL: outputs differ from $golden (lines above: - expected, + now)" >&2
    exit 1
fi
echo "ok: $(wc -l < "$out") outputs of ${#names[@]} flag sets unchanged"
