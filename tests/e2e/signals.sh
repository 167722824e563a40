# e2e: SIGTERM, SIGHUP and Ctrl-C end the game with status 0 and the terminal restored; ^Z then fg
# redraws the screen and stays paused.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

for sig in TERM HUP; do
    start_game
    wait_arena || fail "no arena before SIG$sig"
    pid=$(game_pid)
    [[ -n "$pid" ]] || fail "cannot find the game's pid"
    kill -s "$sig" "$pid"
    expect_exit 0
    screen_text | grep -qF "wrapper done" || fail "the shell did not get the terminal back after SIG$sig"
done

start_game
wait_arena || fail "no arena before Ctrl-C"
tm send-keys -t e2e C-c
expect_exit 0

# ^Z and fg need a job-control shell: an interactive bash in the pane.
new_session 80 24 \
    "env LANG=C.UTF-8 TERM=xterm-256color PS1='e2e\$ ' bash --norc --noprofile -i"
wait_for 'e2e$' 5 || fail "no interactive shell"
rm -f "$E2E_WORK/exit" "$E2E_WORK/stty.after"
tm send-keys -t e2e "cd $E2E_WORK && stty -g > stty.before && clear && '$E2E_BIN' --no-intro --save '$E2E_WORK/game.dbsave'" Enter
wait_arena || fail "no arena in the job-control shell"
tm send-keys -t e2e C-z
wait_for "Stopped" 5 || fail "^Z did not stop the game"
arena_drawn && fail "the arena is still on screen after ^Z (terminal not restored)"
# fg's status is the game's; record it and the modes only once the game really ends.
tm send-keys -t e2e "fg; echo EXIT=\$? > exit; stty -g > stty.after" Enter
wait_for "PAUSED" 5 || fail "after fg the game is not paused"
wait_arena 5 || fail "after fg the arena was not redrawn"
quit_game
expect_exit 0

echo "ok: signals"
