# e2e: a game nobody plays pauses by itself (issue 12: an abandoned game, a hung SSH client,
# played on forever): after --idle-pause seconds without a key the clock stops, the screen says
# why, and p resumes. A key before the limit keeps the game running.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

tick_of() { screen_text | grep -oE 'tick [0-9]+' | head -n 1 | grep -oE '[0-9]+'; }

start_game --idle-pause 2 --tps 20
wait_arena 10 || fail "the arena was not drawn"
wait_for "PAUSED" 8 || fail "no pause after 2 s without a key"
screen_text | grep -qF "no key for 2 s" || fail "the screen does not say why it paused"
t1=$(tick_of)
sleep 1
t2=$(tick_of)
[[ -n "$t1" && "$t1" == "$t2" ]] || fail "the clock runs while idle-paused ($t1 -> $t2)"
tm send-keys -t e2e p
wait_gone "PAUSED" 5 || fail "p did not resume"
# Keys keep it running: press one every half second for 3 s (past the 2 s limit).
for _ in 1 2 3 4 5 6; do
    tm send-keys -t e2e Right
    sleep 0.5
done
screen_text | grep -qF "PAUSED" && fail "paused although keys were pressed"
quit_game
expect_exit 0
echo "ok: an idle game pauses"
