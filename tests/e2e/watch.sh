# e2e: watch mode. With --player cmd:example_bot the bot plays the player's side: the game runs
# by itself, `>` / `<` change the speed (the status line says "watch Nx"), p pauses and o plays
# exactly one tick, the NPC learns from the bot (training ends), the debug pane opens; q exits 0
# and the bot's process is gone. A bot that answers garbage: the message says why, its side
# stands still, the game goes on.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"
BOT="$(dirname "$E2E_BIN")/example_bot"
FAKE="$(cd "$(dirname "$0")/../protocol" && pwd)/fake_bot.py"
[[ -x "$BOT" ]] || fail "no example bot at $BOT (CMake builds it next to the game)"
MARK="watch-e2e-$$"
tick_now() { screen_text | grep -oE 'tick [0-9]+' | head -n1 | grep -oE '[0-9]+'; }

start_game --seed 7 --train-ticks 30 --bot-log "$E2E_WORK/bot.log" --player "cmd:$BOT $MARK"
wait_arena 15 || fail "the arena was not drawn"
wait_for "watch 1x" 15 || fail "no 'watch 1x' on the status line"
t1=$(tick_now)
sleep 1
t2=$(tick_now)
((t2 > t1)) || fail "the game does not run by itself in watch mode ($t1 -> $t2)"
wait_for "TRAINING OVER" 10 || fail "the NPC did not finish training on the bot's play"

tm send-keys -t e2e '>' '>' '>'
wait_for "watch 8x" 5 || wait_for "watch speed: 8x" 5 || fail "> did not raise the speed to 8x"
t1=$(tick_now)
sleep 1
t2=$(tick_now)
((t2 - t1 > 25)) || fail "at 8x the game ran only $((t2 - t1)) ticks in a second"
tm send-keys -t e2e '<'
wait_for "watch speed: 4x" 5 || fail "< did not lower the speed to 4x"

tm send-keys -t e2e p
wait_for "p resume" 5 || fail "p did not pause"
t1=$(tick_now)
sleep 0.5
[[ "$(tick_now)" == "$t1" ]] || fail "the game runs while paused"
tm send-keys -t e2e o
wait_for "tick $((t1 + 1))" 5 || fail "o did not play exactly one tick (from $t1)"
tm send-keys -t e2e o
wait_for "tick $((t1 + 2))" 5 || fail "a second o did not play one more tick"
sleep 0.3
[[ "$(tick_now)" == "$((t1 + 2))" ]] || fail "o played more than one tick"

tm send-keys -t e2e v
wait_for "zone 5x5" 5 || fail "v did not open the debug pane in watch mode"
tm send-keys -t e2e p
quit_game
expect_exit 0
sleep 0.2
if pgrep -f "$MARK" > /dev/null; then
    fail "the bot's process outlived the game"
fi

# A bad bot: the game says why and goes on, the player's side standing still.
start_game --seed 7 --bot-log "$E2E_WORK/bot.log" --player "cmd:bad=python3 $FAKE malformed $E2E_WORK/t 20 $MARK"
wait_for "the player stands still: its bot failed at tick 20: malformed JSON" 20 \
    || fail "no message saying the bot's answer was malformed and the player stands still"
t1=$(tick_now)
sleep 1
t2=$(tick_now)
((t2 > t1)) || fail "the game stopped with the bot ($t1 -> $t2)"
quit_game
expect_exit 0
if pgrep -f "$MARK" > /dev/null; then
    fail "the bad bot's process outlived its error"
fi
echo "ok: watch mode"
