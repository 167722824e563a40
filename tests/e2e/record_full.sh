# e2e: an interactive recording that cannot be written (a full disk: /dev/full) is reported when
# the game ends: "dodgeball: --record: writing ... failed" and exit status 1, and the save is still
# written (issue 14: the recorder's error after finish() used to be dropped).
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

cat > "$E2E_WORK/run.sh" << SCRIPT
cd "$E2E_WORK"
"$E2E_BIN" --no-intro --save "$E2E_WORK/g.dbsave" --record /dev/full 2> "$E2E_WORK/err"
echo "EXIT=\$?" > "$E2E_WORK/exit"
sleep 30
SCRIPT
new_session 80 24 "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color bash --norc --noprofile $E2E_WORK/run.sh"
wait_arena 10 || fail "the arena was not drawn"
sleep 0.5
quit_game
wait_file "$E2E_WORK/exit" 10 || fail "the game did not exit"
[[ "$(cat "$E2E_WORK/exit")" == "EXIT=1" ]] || fail "expected exit status 1, got '$(cat "$E2E_WORK/exit")' (stderr: $(cat "$E2E_WORK/err"))"
grep -qF -- "dodgeball: --record: writing '/dev/full' failed" "$E2E_WORK/err" ||
    fail "no --record error on stderr (got: $(cat "$E2E_WORK/err"))"
[[ -s "$E2E_WORK/g.dbsave" ]] || fail "the save was not written"
echo "ok: a recording that cannot be written is reported"
