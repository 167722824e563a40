#!/bin/sh
# Refuse doctest case names that CTest's discovery mangles: doctest_discover_tests hands the names
# to CMake as a list, so a ';' splits a name (each fragment matches no case and "passes") and an
# unbalanced '[' or ']' swallows the names after it into one entry. Both would never run.
# Usage: check_test_names.sh PATH/TO/dodge_tests
out=$("$1" --list-test-cases) || exit 1
[ -n "$out" ] || exit 1
printf '%s\n' "$out" | awk '
    /^\[doctest\]/ { next }
    {
        depth = 0; bad = 0
        for (i = 1; i <= length($0); i++) {
            c = substr($0, i, 1)
            if (c == "[") depth++
            else if (c == "]") { if (--depth < 0) bad = 1 }
            else if (c == ";") bad = 1
        }
        if (depth != 0) bad = 1
        if (bad) { print "a test name CTest cannot run: " $0; n++ }
        names++
    }
    END { if (names == 0) { print "no test names listed"; exit 1 } exit n > 0 }'
