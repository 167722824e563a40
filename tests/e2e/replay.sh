# e2e: replay. An interactive game (a bot plays, so it runs by itself) recorded with --record and
# --trace, with a training end, background solves, c, a mode key, + and a confirmed X in it, then
# `dodgeball replay --headless --trace` writes every trace line identical. In the terminal the
# replay runs, pauses, steps one tick, seeks (g), opens the debug pane and quits with q. A start
# save whose hash differs and a missing terminal are refused with a message.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"
tick_now() { screen_text | grep -oE 'tick [0-9]+' | head -n1 | grep -oE '[0-9]+'; }
REC="$E2E_WORK/game.rec"

start_game --seed 7 --train-ticks 60 --time-limit 200 --player kiter --record "$REC" \
    --trace "$E2E_WORK/play.trace"
wait_arena 15 || fail "the arena was not drawn"
tm send-keys -t e2e '>' '>' '>'
wait_for "TRAINING OVER" 20 || fail "training did not end"
tm send-keys -t e2e c
wait_for "policy computed from" 5 || fail "c did not compute a policy"
tm send-keys -t e2e 3
wait_for "mode mdp-fsm" 5 || fail "3 did not switch the mode"
tm send-keys -t e2e +
wait_for "easier" 5 || fail "+ did not make the NPC easier"
sleep 3
tm send-keys -t e2e X
wait_for "Forget everything learned?" 5 || fail "X did not ask"
tm send-keys -t e2e y
wait_for "learning cleared" 5 || fail "X y did not clear the learning"
wait_for "TRAINING OVER" 30 || fail "training did not end again after X"
sleep 4
quit_game
expect_exit 0 20
grep -q '^#% replay 2' "$REC" || fail "the recording has no '#% replay 2' line"
for what in ' solve$' ' mode mdp-fsm$' ' mistakes ' ' reset$' ' restart$' ' submit$' ' install '; do
    grep -qE "^#% [0-9]+$what" "$REC" || fail "the recording has no '$what' event"
done

"$E2E_BIN" replay --headless "$REC" --trace "$E2E_WORK/replay.trace" > "$E2E_WORK/summary.json" \
    || fail "replay --headless failed: $(cat "$E2E_WORK/summary.json")"
n=$(wc -l < "$E2E_WORK/play.trace")
((n > 300)) || fail "the game was only $n ticks long"
cmp -s "$E2E_WORK/play.trace" "$E2E_WORK/replay.trace" \
    || fail "the replay's trace differs from the game's: $(diff "$E2E_WORK/play.trace" "$E2E_WORK/replay.trace" | head -n 4)"

# A game that starts from the save the first one left (a learner with a policy) replays too.
start_game --seed 7 --train-ticks 60 --time-limit 200 --player kiter --save "$E2E_WORK/game1.dbsave" \
    --record "$E2E_WORK/game2.rec" --trace "$E2E_WORK/play2.trace"
wait_arena 15 || fail "the second game drew no arena"
tm send-keys -t e2e '>' '>' '>'
sleep 4
quit_game
expect_exit 0 20
grep -qE '^#% start game2.rec.start.dbsave fnv1a64=[0-9a-f]{16} save=.*game1.dbsave$' \
    "$E2E_WORK/game2.rec" || fail "the second recording does not name its start save"
"$E2E_BIN" replay --headless "$E2E_WORK/game2.rec" --trace "$E2E_WORK/replay2.trace" > /dev/null \
    || fail "the second game's replay failed"
head -n1 "$E2E_WORK/play2.trace" | grep -q '"policy":"' || fail "the second game did not start with a policy"
cmp -s "$E2E_WORK/play2.trace" "$E2E_WORK/replay2.trace" \
    || fail "the second game's replay differs: $(diff "$E2E_WORK/play2.trace" "$E2E_WORK/replay2.trace" | head -n 4)"

# In the terminal.
cat > "$E2E_WORK/replay.sh" << SCRIPT
cd "$E2E_WORK"
"$E2E_BIN" replay --ascii "$REC"
echo "EXIT=\$?" > "$E2E_WORK/exit"
sleep 30
SCRIPT
rm -f "$E2E_WORK/exit"
new_session 80 24 "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color bash --norc --noprofile $E2E_WORK/replay.sh"
wait_arena 15 || fail "the replay drew no arena"
wait_for "replay " 5 || fail "no 'replay T/N' on the status line"
t1=$(tick_now)
sleep 1
t2=$(tick_now)
((t2 > t1)) || fail "the replay does not run ($t1 -> $t2)"
tm send-keys -t e2e p
wait_for "p resume" 5 || fail "p did not pause the replay"
t1=$(tick_now)
tm send-keys -t e2e o
wait_for "tick $((t1 + 1))" 5 || fail "o did not play one tick (from $t1)"
tm send-keys -t e2e g 1 5 0 Enter
wait_for "at tick 150 (seek took" 10 || fail "g 150 Enter did not seek to tick 150"
wait_for "tick 150" 5 || fail "the screen is not at tick 150 after the seek"
tm send-keys -t e2e v
wait_for "zone 5x5" 5 || fail "v did not open the debug pane in the replay"
tm send-keys -t e2e q
wait_file "$E2E_WORK/exit" 10 || fail "q did not end the replay"
[[ "$(cat "$E2E_WORK/exit")" == "EXIT=0" ]] || fail "replay exit status: $(cat "$E2E_WORK/exit")"

# Refusals.
printf 'not the start save' > "$E2E_WORK/other.dbsave"
if "$E2E_BIN" replay --headless "$REC" --save "$E2E_WORK/other.dbsave" 2> "$E2E_WORK/err"; then
    fail "a start save with another hash was accepted"
fi
grep -q "other.dbsave" "$E2E_WORK/err" && grep -q "game.rec.start.dbsave" "$E2E_WORK/err" \
    || fail "the hash error does not name both saves: $(cat "$E2E_WORK/err")"
if "$E2E_BIN" replay "$REC" < /dev/null > "$E2E_WORK/out" 2> "$E2E_WORK/err"; then
    fail "replay without a terminal exited 0"
fi
grep -q "^dodgeball: replay: " "$E2E_WORK/err" || fail "no clear error without a terminal: $(cat "$E2E_WORK/err")"
echo "ok: replay"
