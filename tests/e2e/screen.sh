# e2e: at 80x24 and 160x48 the arena border and status line are drawn, ? shows and hides the help,
# q exits with status 0 and the terminal modes are restored.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

check_screen() {
    wait_arena || fail "no arena border at ${E2E_W:-80}x${E2E_H:-24}"
    wait_for "You 0 : 0 NPC" || screen_text | grep -qE 'You [0-9]+ : [0-9]+ NPC' \
        || fail "no score on the status line"
    screen_text | grep -qE 'match [0-9]+' || fail "no match number on the status line"
    screen_text | grep -qE '[0-9]+:[0-9]{2} left' || fail "no clock on the status line"
    screen_text | grep -qF "? help" || fail "no help hint on the status line"
    # The player and the NPC are on the board.
    screen_text | grep -qF "@" || fail "no player '@' on the board"
    screen_text | grep -qF "N" || fail "no NPC on the board"
}

# 80x24, Unicode locale.
start_game --seed 7
check_screen
# The tick counter advances on its own (the loop runs without keys).
t1=$(screen_text | grep -oE 'tick [0-9]+' | head -n1)
wait_for "tick" 1
sleep 0.5
t2=$(screen_text | grep -oE 'tick [0-9]+' | head -n1)
[[ -n "$t1" && "$t1" != "$t2" ]] || fail "the tick did not advance ('$t1' then '$t2')"

tm send-keys -t e2e '?'
wait_for "Keys" 5 || fail "? did not show the help"
for k in "arrows" "w a s d" "h j k l" "space" "p, ESC" "Enter" "quit"; do
    screen_text | grep -qF -- "$k" || fail "help does not list '$k'"
done
close_help || fail "? did not hide the help"

tm send-keys -t e2e p
wait_for "PAUSED" 5 || fail "p did not pause"
tm send-keys -t e2e p
wait_gone "PAUSED" 5 || fail "p did not resume"

quit_game
expect_exit 0

# 160x48, ASCII forced.
E2E_W=160 E2E_H=48 start_game --ascii
E2E_W=160 E2E_H=48 check_screen
screen_text | grep -qE '#{54}' || fail "--ascii at 160x48: expected a 54-column '#' wall (square cells)"
screen_text | grep -qE '[┌─│]' && fail "--ascii still drew box-drawing characters"
quit_game
expect_exit 0

echo "ok: screen"
