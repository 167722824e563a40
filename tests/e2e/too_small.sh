# e2e: a too-small window shows "terminal too small", the game waits, and it recovers when
# enlarged; a storm of absurd sizes does not kill it.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

start_game
wait_arena || fail "no arena at 80x24"

tick_now() { screen_text | grep -oE 'tick [0-9]+' | head -n1 | grep -oE '[0-9]+'; }

t1=$(tick_now)
tm resize-window -t e2e -x 30 -y 10
wait_for "terminal too small" 5 || fail "30x10 did not show 'terminal too small'"
wait_for "have 30x10" 2 || fail "the too-small screen does not name the size"
screen_text | grep -qF "need " || fail "the too-small screen does not say what is needed"
# Keys other than q are ignored while too small.
tm send-keys -t e2e p '?'
sleep 1.5

tm resize-window -t e2e -x 80 -y 24
wait_arena 5 || fail "the arena did not come back at 80x24"
wait_gone "terminal too small" 5 || fail "the too-small message stayed after enlarging"
t2=$(tick_now)
# 1.5 s at 10 tps would be 15 ticks: the game must have been paused while too small.
[[ -n "$t1" && -n "$t2" ]] && ((t2 - t1 < 10)) || fail "the game kept running while too small (tick $t1 -> $t2)"
screen_text | grep -qF "PAUSED" && fail "p acted while too small"
screen_text | grep -qF "Keys" && fail "? acted while too small"
resumed=no
for ((i = 0; i < 30; ++i)); do
    t3=$(tick_now)
    if [[ -n "$t3" ]] && ((t3 >= t2 + 3)); then
        resumed=yes
        break
    fi
    sleep 0.1
done
[[ $resumed == yes ]] || fail "the game did not resume by itself after enlarging"

# A resize storm, absurd sizes included.
for i in $(seq 1 15); do
    for sz in "1 1" "4 4" "1000 30" "30 10" "2 200" "160 48" "80 24"; do
        set -- $sz
        tm resize-window -t e2e -x "$1" -y "$2"
    done
done
[[ -n "$(game_pid)" ]] || fail "the game died during the resize storm"
wait_arena 5 || fail "no arena after the resize storm"

# q works while too small.
tm resize-window -t e2e -x 20 -y 6
wait_for "terminal" 5 || fail "no too-small message at 20x6"
quit_game
expect_exit 0

echo "ok: too small"
