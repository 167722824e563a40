# e2e: the debug pane. At 80x24 (Unicode) and 160x48 (ASCII) `v` shows it beside the arena without
# touching the arena's border or the status line; S enters step mode (the game stops) and each `.`
# advances the sweep counter by one, G converges, 0 resets, S resumes play; on a terminal too
# narrow for a pane beside the arena it overlays; q still exits 0 with the terminal restored.
set -u
export LC_ALL=C.UTF-8 # ${line:x:n} counts characters, not bytes
source "$(dirname "$0")/common.sh" "${1:-}"

# row N: screen row N (0-based).
row() { screen_text | sed -n "$(($1 + 1))p"; }
tick_now() { screen_text | grep -oE 'tick [0-9]+' | head -n1 | grep -oE '[0-9]+'; }
repeat() { local s="" i; for ((i = 0; i < $2; ++i)); do s+=$1; done; printf '%s' "$s"; }

# arena_intact W H MODE: the arena's walls (box drawing or solid '#') are whole, the columns between
# the arena and the pane are blank, the status line shows the score and the match.
arena_intact() {
    local w=$1 h=$2 mode=$3 y line
    local lastRow=18 # the arena is 17 rows from row 2 for the default 25x15 arena
    if [[ $mode == unicode ]]; then
        [[ "$(row 2)" == "┌$(repeat ─ 51)┐"* ]] || fail "${w}x${h}: the arena's top border is broken"
        [[ "$(row $lastRow)" == "└$(repeat ─ 51)┘"* ]] || fail "${w}x${h}: the arena's bottom border is broken"
        for ((y = 3; y < lastRow; ++y)); do
            line=$(row $y)
            [[ "${line:0:1}" == "│" && "${line:52:1}" == "│" ]] || fail "${w}x${h}: side border broken on row $y"
        done
        for ((y = 2; y < h; ++y)); do
            line=$(row $y)
            [[ "${line:53:2}" == "  " || ${#line} -le 53 ]] || fail "${w}x${h}: the gap beside the arena is not blank on row $y: '${line:53:2}'"
        done
    else
        [[ "$(row 2)" == "$(repeat '#' 54) "* ]] || fail "${w}x${h}: the arena's top wall is broken"
        [[ "$(row $lastRow)" == "$(repeat '#' 54) "* ]] || fail "${w}x${h}: the arena's bottom wall is broken"
        for ((y = 3; y < lastRow; ++y)); do
            line=$(row $y)
            [[ "${line:0:2}" == "##" && "${line:52:3}" == "## " ]] || fail "${w}x${h}: side wall broken on row $y"
        done
    fi
    row 0 | grep -qE '^ You [0-9]+ : [0-9]+ NPC \| match [0-9]+ \| [0-9]+:[0-9]{2} left \| tick [0-9]+' \
        || fail "${w}x${h}: the status line's first row is not intact"
}

# pane_shown W H: the pane's title is on row 2, right of the arena.
pane_shown() {
    local line
    line=$(row 2)
    [[ "${line:55}" == *"zone 5x5"* ]] || fail "${1}x${2}: no pane title right of the arena"
}

step_mode() {
    local w=$1 h=$2 t1 t2
    tm send-keys -t e2e S
    wait_for "STEP" 5 || fail "${w}x${h}: S did not enter step mode"
    wait_for "sweep 0  res inf" 5 || fail "${w}x${h}: step mode does not start at sweep 0"
    t1=$(tick_now)
    tm send-keys -t e2e .
    wait_for "sweep 1  res" 5 || fail "${w}x${h}: . did not run sweep 1"
    tm send-keys -t e2e .
    wait_for "sweep 2  res" 5 || fail "${w}x${h}: . did not run sweep 2"
    tm send-keys -t e2e .
    wait_for "sweep 3  res" 5 || fail "${w}x${h}: . did not run sweep 3"
    screen_text | grep -qE 'res [0-9.e-]+ [0-9.e-]+ [0-9.e-]+' || fail "${w}x${h}: no residual history"
    arena_intact "$w" "$h" "$3"
    sleep 0.5
    t2=$(tick_now)
    [[ "$t1" == "$t2" ]] || fail "${w}x${h}: the game ran in step mode (tick $t1 -> $t2)"
    tm send-keys -t e2e G
    wait_for "converged" 5 || fail "${w}x${h}: G did not converge"
    tm send-keys -t e2e 0
    wait_for "sweep 0  res inf" 5 || fail "${w}x${h}: 0 did not reset V"
    tm send-keys -t e2e S
    wait_gone "STEP" 5 || fail "${w}x${h}: S did not leave step mode"
    local i resumed=no
    for ((i = 0; i < 30; ++i)); do
        sleep 0.1
        if [[ "$(tick_now)" != "$t2" ]]; then
            resumed=yes
            break
        fi
    done
    [[ $resumed == yes ]] || fail "${w}x${h}: play did not resume after step mode"
}

# 80x24, Unicode: train briefly so there is a policy to look at.
start_game --seed 7 --train-ticks 30
wait_arena || fail "no arena at 80x24"
wait_for "NPC: mdp" 15 || fail "no policy after 30 training ticks"
tm send-keys -t e2e v
wait_for "value zone 5x5" 5 || fail "v did not show the pane at 80x24"
pane_shown 80 24
arena_intact 80 24 unicode
wait_for "? help" 5 || fail "80x24: the status line's hints are gone"
screen_text | grep -qE 'sweep [0-9]+  res' || fail "80x24: no solver status in the pane"
screen_text | grep -qF "hits/100" || fail "80x24: no learning curve in the pane"
# The help lists the pane's keys.
tm send-keys -t e2e '?'
wait_for "Keys" 5 || fail "? did not show the help"
for k in "debug pane" "H J K L"; do
    screen_text | grep -qF -- "$k" || fail "help does not list '$k'"
done
# 80x24 holds the keys on two pages: ? turns the page, then closes the help.
tm send-keys -t e2e '?'
wait_for "(2/2)" 5 || fail "? did not turn the help's page"
for k in "step mode" "one sweep"; do
    screen_text | grep -qF -- "$k" || fail "help does not list '$k'"
done
tm send-keys -t e2e '?'
wait_gone "one sweep" 5 || fail "? did not hide the help"
# The ego level, then back.
tm send-keys -t e2e z
wait_for "value ego cells" 5 || fail "z did not switch to the ego level"
arena_intact 80 24 unicode
tm send-keys -t e2e z
wait_for "value zone 5x5" 5 || fail "z did not switch back to the zone level"
step_mode 80 24 unicode
# v hides the pane: the arena is centred again.
tm send-keys -t e2e v
wait_gone "zone 5x5" 5 || fail "v did not hide the pane"
quit_game
expect_exit 0

# 160x48, ASCII forced: the pane uses the space (big zone blocks, numbers).
E2E_W=160 E2E_H=48 start_game --ascii --seed 7 --train-ticks 30
wait_arena || fail "no arena at 160x48"
wait_for "NPC: mdp" 15 || fail "no policy after 30 training ticks at 160x48"
tm send-keys -t e2e v n
wait_for "value zone 5x5" 5 || fail "v did not show the pane at 160x48"
pane_shown 160 48
arena_intact 160 48 ascii
wait_for "Q^" 5 || fail "160x48: n did not show the cursor's Q-values"
screen_text | grep -qF "visits of this slice" || fail "160x48: no second (visits) map in the big pane"
screen_text | grep -qE '[┌─│]' && fail "--ascii: the pane drew box-drawing characters"
step_mode 160 48 ascii
quit_game
expect_exit 0

# 60x24: no room beside or below the arena, the pane overlays the right half.
E2E_W=60 E2E_H=24 start_game --seed 7
wait_arena || fail "no arena at 60x24"
tm send-keys -t e2e v
wait_for "zone 5x5" 5 || fail "v did not overlay the pane at 60x24"
row 0 | grep -qE '^ You [0-9]+ : [0-9]+ NPC' || fail "60x24: the overlay hid the status line"
quit_game
expect_exit 0

echo "ok: debug pane"
