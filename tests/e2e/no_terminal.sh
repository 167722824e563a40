# e2e: without a usable terminal (stdout not a tty, TERM dumb, unset or unknown) the game prints a
# one-line error pointing to --headless and exits non-zero, without touching the terminal.
set -u
source "$(dirname "$0")/common.sh" "${1:-}"

"$E2E_BIN" < /dev/null > "$E2E_WORK/out" 2> "$E2E_WORK/err"
rc=$?
[[ $rc -ne 0 ]] || fail "stdout not a tty: exit status 0"
grep -qF -- "--headless" "$E2E_WORK/out" "$E2E_WORK/err" || fail "stdout not a tty: no mention of --headless (got: $(cat "$E2E_WORK/err"))"

# Inside a real terminal but with a TERM curses cannot use.
for term in dumb nosuchterminal-xyz ""; do
    cat > "$E2E_WORK/run.sh" << SCRIPT
cd "$E2E_WORK"
if [ -n "$term" ]; then export TERM="$term"; else unset TERM; fi
"$E2E_BIN" 2> "$E2E_WORK/err"
echo "EXIT=\$?" > "$E2E_WORK/exit"
sleep 30
SCRIPT
    rm -f "$E2E_WORK/exit" "$E2E_WORK/err"
    new_session 80 24 "env LANG=C.UTF-8 bash --norc --noprofile $E2E_WORK/run.sh"
    wait_file "$E2E_WORK/exit" 10 || fail "TERM='$term': the game did not exit"
    [[ "$(cat "$E2E_WORK/exit")" != "EXIT=0" ]] || fail "TERM='$term': exit status 0"
    grep -qF -- "--headless" "$E2E_WORK/err" || fail "TERM='$term': no mention of --headless (got: $(cat "$E2E_WORK/err"))"
    [[ $(wc -l < "$E2E_WORK/err") -eq 1 ]] || fail "TERM='$term': expected one line on stderr, got: $(cat "$E2E_WORK/err")"
done

echo "ok: no terminal"
