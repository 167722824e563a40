# e2e (issue 12): the newcomer's first seconds are fair. The world does not tick before the
# player's first key (the intro card on a first start, "Press any key to start" on a start from a
# save), then counts down 3-2-1 before it ticks; the same after a match restart and after a
# pause. Watch mode (a bot plays) starts at once.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

tick_of() { screen_text | grep -oE 'tick [0-9]+' | head -n 1 | grep -oE '[0-9]+'; }

# countdown_then_runs WHAT: the 3-2-1 shows, the clock stands still through it, then runs.
countdown_then_runs() {
    local what=$1 t0 t1 start end
    start=$(date +%s%N)
    wait_for "get ready: 3" 5 || fail "$what: no 'get ready: 3'"
    t0=$(tick_of)
    wait_for "get ready: 1" 5 || fail "$what: the countdown did not reach 1"
    t1=$(tick_of)
    [[ -n "$t0" && "$t0" == "$t1" ]] || fail "$what: the clock ran during the countdown ($t0 -> $t1)"
    wait_gone "get ready:" 5 || fail "$what: the countdown did not end"
    end=$(date +%s%N)
    (((end - start) / 1000000 >= 2500)) || fail "$what: the countdown took only $(((end - start) / 1000000)) ms"
    sleep 0.5
    [[ "$(tick_of)" != "$t1" ]] || fail "$what: the clock did not run after the countdown"
}

save="$E2E_WORK/fair.dbsave"
# Matches of 2 s, so a restart comes soon.
E2E_INTRO=1 start_game --save "$save" --time-limit 20
wait_for "How to play" 10 || fail "a first start shows no 'How to play' card"
sleep 1.5
[[ "$(tick_of)" == 0 ]] || fail "the world ticked behind the card (tick $(tick_of))"
tm send-keys -t e2e x
countdown_then_runs "first match"
wait_for "Match 1 over" 10 || fail "match 1 did not end"
tm send-keys -t e2e Enter
countdown_then_runs "match 2"
wait_for "Match 2 over" 10 || fail "match 2 did not end"
tm send-keys -t e2e Enter
wait_for "get ready:" 5 || fail "match 3: no countdown"
wait_gone "get ready:" 5 || fail "match 3: the countdown did not end"
tm send-keys -t e2e p
wait_for "PAUSED" 5 || fail "p did not pause"
tm send-keys -t e2e p
countdown_then_runs "resume after p"
quit_game
expect_exit 0

# A start from the save: no card, but the first match still waits for a key.
E2E_INTRO=1 start_game --save "$save" --time-limit 20
wait_for "Press any key to start" 10 || fail "a start from a save does not wait for a key"
sleep 1.5
[[ "$(tick_of)" == 0 ]] || fail "the world ticked before the first key (tick $(tick_of))"
tm send-keys -t e2e Right
countdown_then_runs "first match from a save"
quit_game
expect_exit 0

# Watch mode: a bot plays the player's side, nobody needs to press a key.
E2E_INTRO=1 start_game --save "$save" --time-limit 20 --player sidestepper
wait_arena 10 || fail "watch mode: no arena"
sleep 1.5
screen_text | grep -qE "Press any key|get ready:" && fail "watch mode waits for a key or counts down"
[[ "$(tick_of)" != 0 ]] || fail "watch mode: the world does not tick"
quit_game
expect_exit 0
# --no-intro (tests, scripts): no wait and no countdown.
start_game --save "$save" --time-limit 20
wait_arena 10 || fail "--no-intro: no arena"
sleep 1
screen_text | grep -qE "Press any key|get ready:" && fail "--no-intro waits for a key or counts down"
[[ "$(tick_of)" != 0 ]] || fail "--no-intro: the world does not tick"
quit_game
expect_exit 0
echo "ok: fair start"
