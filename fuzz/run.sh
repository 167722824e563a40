#!/usr/bin/env bash
# Build the libFuzzer targets (clang, ASan + UBSan) if needed and run each for SECONDS on a copy of
# its seed corpus (fuzz/corpus/<target>/ is never written), one target per core at a time. Fails
# on any crash, leak, sanitizer report or timeout; the reproducer is kept in
# $DODGE_FUZZ_BUILD/fuzz-artifacts/.
#   fuzz/run.sh 60                      # 60 s per target
#   DODGE_FUZZ_BUILD=/tmp/bf fuzz/run.sh 10
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${DODGE_FUZZ_BUILD:-$root/build/fuzz}
targets=(save_loader script_parser mdp_parser)

if [ ! -f "$build/CMakeCache.txt" ]; then
    CXX=${DODGE_FUZZ_CXX:-clang++} cmake -S "$root" -B "$build" -DDODGE_FUZZ=ON -DDODGE_BENCH=OFF \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" \
        >/dev/null
fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
# The targets run side by side, DODGE_FUZZ_JOBS (default: one per core) at a time; libFuzzer uses
# one thread, so each still gets a core for its SECONDS. Their reports follow in target order.
fuzz_jobs=${DODGE_FUZZ_JOBS:-$(nproc)}
for t in "${targets[@]}"; do
    mkdir -p "$work/$t"
    cp "$root/fuzz/corpus/$t/"* "$work/$t/"
    while (($(jobs -rp | wc -l) >= fuzz_jobs)); do wait -n || true; done
    echo "== fuzz_$t: ${seconds}s"
    (
        if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
            "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
            -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/$t-" \
            "$work/$t" >"$work/$t.log" 2>&1; then
            echo 0 >"$work/$t.rc"
        else
            echo $? >"$work/$t.rc"
        fi
    ) &
done
wait
status=0
for t in "${targets[@]}"; do
    if [ "$(cat "$work/$t.rc")" = 0 ]; then
        echo "   fuzz_$t:"
        grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t.log" | sed 's/^/   /'
    else
        status=1
        echo "!! fuzz_$t failed (exit $(cat "$work/$t.rc")); last lines of its log:"
        tail -n 40 "$work/$t.log"
        ls "$artifacts" | grep "^$t-" | sed 's/^/   artifact: /' || true
    fi
done
exit $status
