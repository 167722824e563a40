# e2e: the loop sleeps between ticks: well under 5% CPU while playing at 10 tps, ~0 while paused.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

start_game --tps 10
wait_arena || fail "no arena"
pid=$(game_pid)
[[ -n "$pid" && -r /proc/$pid/stat ]] || fail "cannot find the game's pid"
hz=$(getconf CLK_TCK)

a=$(cpu_ticks "$pid")
sleep 3
b=$(cpu_ticks "$pid")
used=$((b - a))
# 5% of 3 s is 0.15 s.
((used * 100 < 15 * hz)) || fail "playing used $used/$hz s of CPU in 3 s (>= 5%)"

tm send-keys -t e2e p
wait_for "PAUSED" 5 || fail "p did not pause"
a=$(cpu_ticks "$pid")
sleep 2
b=$(cpu_ticks "$pid")
paused=$((b - a))
((paused * 100 <= 1 * hz * 2)) || fail "paused used $paused/$hz s of CPU in 2 s"

quit_game
expect_exit 0
echo "ok: idle cpu (playing $used, paused $paused clock ticks of 1/$hz s)"
