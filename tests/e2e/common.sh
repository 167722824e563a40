# Shared helpers for the tmux end-to-end tests: `source "$(dirname "$0")/common.sh" "$1"`.
# Run directly (CTest registers every *.sh here) it only checks the prerequisites: tmux and an
# executable game binary.
#
# Each test gets a private tmux server (-L dodge-e2e-PID, no config) that is killed on exit, a
# scratch directory, and helpers that poll the screen with a timeout instead of sleeping.

E2E_BIN=${1:-}
if [[ -z "$E2E_BIN" || ! -x "$E2E_BIN" ]]; then
    echo "FAIL: usage: bash $0 PATH_TO_dodgeball (got '${E2E_BIN}')" >&2
    exit 1
fi
if ! command -v tmux > /dev/null; then
    echo "FAIL: tmux is not installed" >&2
    exit 1
fi
E2E_BIN=$(cd "$(dirname "$E2E_BIN")" && pwd)/$(basename "$E2E_BIN")
E2E_SOCK="dodge-e2e-$$"
E2E_WORK=$(mktemp -d "${TMPDIR:-/tmp}/dodge-e2e.XXXXXX")

tm() { tmux -L "$E2E_SOCK" -f /dev/null "$@"; }

e2e_cleanup() {
    tmux -L "$E2E_SOCK" kill-server > /dev/null 2>&1 || true
    rm -rf "$E2E_WORK"
}
trap e2e_cleanup EXIT

# new_session W H COMMAND: (re)create the session "e2e". A placeholder session keeps the server
# alive meanwhile, so killing the old session never races with starting the new one.
new_session() {
    local w=$1 h=$2 cmd=$3
    tm has-session -t keep > /dev/null 2>&1 || tm new-session -d -s keep -x 20 -y 5 "sleep 600"
    tm kill-session -t e2e > /dev/null 2>&1 || true
    tm new-session -d -s e2e -x "$w" -y "$h" "$cmd"
}

screen_text() { tm capture-pane -p -t e2e 2> /dev/null; }

fail() {
    echo "FAIL: $*" >&2
    echo "----- screen -----" >&2
    screen_text >&2 || true
    echo "------------------" >&2
    exit 1
}

# wait_for TEXT [SECONDS]: poll the screen until it shows TEXT (fixed string).
wait_for() {
    local text=$1 limit=${2:-10} i
    for ((i = 0; i < limit * 10; ++i)); do
        if screen_text | grep -qF -- "$text"; then
            return 0
        fi
        sleep 0.1
    done
    return 1
}

# wait_gone TEXT [SECONDS]: poll the screen until TEXT is no longer shown.
wait_gone() {
    local text=$1 limit=${2:-10} i
    for ((i = 0; i < limit * 10; ++i)); do
        if ! screen_text | grep -qF -- "$text"; then
            return 0
        fi
        sleep 0.1
    done
    return 1
}

# wait_file PATH [SECONDS]
wait_file() {
    local path=$1 limit=${2:-10} i
    for ((i = 0; i < limit * 10; ++i)); do
        [[ -s "$path" ]] && return 0
        sleep 0.1
    done
    return 1
}

# start_game [ARGS...]: a WxH (E2E_W x E2E_H, default 80x24) tmux session running the game
# inside a wrapper that records `stty -g` before and after and the exit status.
start_game() {
    local w=${E2E_W:-80} h=${E2E_H:-24} args="" a own_save=0
    # A fresh save is a first start, which opens on the "how to play" card; the tests skip it
    # (E2E_INTRO=1 keeps it, see intro.sh).
    [[ "${E2E_INTRO:-0}" == 1 ]] || args+=" --no-intro"
    for a in "$@"; do
        args+=" $(printf '%q' "$a")"
        [[ "$a" == --save* ]] && own_save=1
    done
    # Each game plays on its own save: the default one is locked by whoever runs the game first,
    # and a save made with other settings (seed, arena) is refused.
    if ((!own_save)); then
        E2E_GAMES=$((${E2E_GAMES:-0} + 1))
        args+=" --save $(printf '%q' "$E2E_WORK/game$E2E_GAMES.dbsave")"
    fi
    cat > "$E2E_WORK/run.sh" << SCRIPT
cd "$E2E_WORK"
stty -g > "$E2E_WORK/stty.before"
"$E2E_BIN"$args
echo "EXIT=\$?" > "$E2E_WORK/exit"
stty -g > "$E2E_WORK/stty.after"
echo "wrapper done"
sleep 30
SCRIPT
    rm -f "$E2E_WORK/exit" "$E2E_WORK/stty.before" "$E2E_WORK/stty.after"
    new_session "$w" "$h" \
        "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color bash --norc --noprofile $E2E_WORK/run.sh"
}

# The game's pid (the wrapper's child), empty when it is not running.
game_pid() {
    local shell
    shell=$(tm list-panes -t e2e -F '#{pane_pid}' 2> /dev/null) || return 0
    pgrep -P "$shell" 2> /dev/null | head -n 1
}

# expect_exit CODE [SECONDS]: the game ended with CODE and left the terminal modes as it found them.
expect_exit() {
    local want=$1 limit=${2:-10}
    wait_file "$E2E_WORK/exit" "$limit" || fail "the game did not exit within ${limit}s"
    local got
    got=$(cat "$E2E_WORK/exit")
    [[ "$got" == "EXIT=$want" ]] || fail "expected exit status $want, got '$got'"
    wait_file "$E2E_WORK/stty.after" 5 || fail "no stty -g after the game"
    if ! cmp -s "$E2E_WORK/stty.before" "$E2E_WORK/stty.after"; then
        fail "terminal modes not restored: before $(cat "$E2E_WORK/stty.before") after $(cat "$E2E_WORK/stty.after")"
    fi
}

# quit_game: q, and y if the game asks to confirm (unsaved learning).
quit_game() {
    tm send-keys -t e2e q
    local i
    for ((i = 0; i < 50; ++i)); do
        [[ -s "$E2E_WORK/exit" ]] && return 0
        if screen_text | grep -qF "Quit?"; then
            tm send-keys -t e2e y
            return 0
        fi
        sleep 0.1
    done
    fail "q neither quit nor asked to confirm"
}

# close_help: ? until the help is gone (at 80x24 it has two pages; ? turns them, then closes).
close_help() {
    local i
    for ((i = 0; i < 5; ++i)); do
        tm send-keys -t e2e '?'
        sleep 0.3
        screen_text | grep -qF "Keys" || return 0
    done
    return 1
}

# The arena is drawn: a full wall row of '#' (ASCII) or a box top (Unicode).
arena_drawn() {
    screen_text | grep -qE '#{20,}|┌─{20,}'
}

wait_arena() {
    local i
    for ((i = 0; i < ${1:-10} * 10; ++i)); do
        arena_drawn && return 0
        sleep 0.1
    done
    return 1
}

if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
    echo "ok: tmux $(tmux -V) and $E2E_BIN are available"
    exit 0
fi
