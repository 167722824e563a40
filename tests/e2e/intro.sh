# e2e (issue 12): a first start in 80x24 opens on the "how to play" card (keys, legend, the
# throwing rule), the game waits for a key, then plays; ? shows the glyph legend; a second start
# on the same save has no card; X asks before forgetting anything.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

save="$E2E_WORK/intro.dbsave"
E2E_INTRO=1 start_game --seed 7 --save "$save"
wait_for "How to play" 10 || fail "a first start shows no 'How to play' card"
for k in "Press any key to start" "the way you face" "your ball" "trains for a minute"; do
    screen_text | grep -qF -- "$k" || fail "the card does not say '$k'"
done
screen_text > "$E2E_WORK/intro.capture"
t1=$(screen_text | grep -oE 'tick [0-9]+' | head -n1)
sleep 0.6
t2=$(screen_text | grep -oE 'tick [0-9]+' | head -n1)
[[ "$t1" == "$t2" ]] || fail "the game ran behind the card ('$t1' then '$t2')"
tm send-keys -t e2e x
wait_gone "How to play" 5 || fail "a key did not close the card"
# Then 3-2-1 (fair_start.sh checks it), then the game runs.
wait_gone "get ready:" 6 || fail "the countdown after the card did not end"
sleep 0.6
t3=$(screen_text | grep -oE 'tick [0-9]+' | head -n1)
[[ "$t3" != "$t2" ]] || fail "the game did not start after the card ('$t2' then '$t3')"
tm send-keys -t e2e '?'
wait_for "the NPC's ball" 5 || fail "? does not show the glyph legend"
close_help || fail "? did not hide the help"
tm send-keys -t e2e X
wait_for "Forget everything learned?" 5 || fail "X did not ask first"
tm send-keys -t e2e n
wait_for "nothing was reset" 5 || fail "any key but y should keep the learning"
quit_game
expect_exit 0
[[ -f "$save" ]] || fail "no save written"

E2E_INTRO=1 start_game --seed 7 --save "$save"
wait_arena || fail "no arena on the second start"
sleep 0.5
screen_text | grep -qF "How to play" && fail "the card shows again on a start from a save"
quit_game
expect_exit 0
if [[ -n "${E2E_CAPTURE_TO:-}" ]]; then cp "$E2E_WORK/intro.capture" "$E2E_CAPTURE_TO"; fi
echo "ok: intro"
