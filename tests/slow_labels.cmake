# Included by ctest after the doctest tests it discovered (CMakeLists.txt): the test cases of the
# doctest suite "slow" get the CTest label `slow`, from one listing of that suite. (doctest's
# ADD_LABELS starts the test binary once per test case at build time instead: 368 starts, about
# 1 s each under the sanitizers.) The names are cut at newlines by hand, not as a CMake list,
# so a name may hold ';' or brackets.
if(NOT EXISTS "${DODGE_TESTS_EXE}")
    return() # not built yet: doctest's include file reports that
endif()
execute_process(COMMAND "${DODGE_TESTS_EXE}" --list-test-cases --test-suite=slow
                OUTPUT_VARIABLE out
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "listing the slow test cases of ${DODGE_TESTS_EXE} failed (${rc}): ${out}")
endif()
while(NOT out STREQUAL "")
    string(FIND "${out}" "\n" end)
    if(end EQUAL -1)
        set(line "${out}")
        set(out "")
    else()
        string(SUBSTRING "${out}" 0 ${end} line)
        math(EXPR next "${end} + 1")
        string(SUBSTRING "${out}" ${next} -1 out)
    endif()
    if(line STREQUAL "" OR line MATCHES "^\\[doctest\\] " OR line MATCHES "^=+$")
        continue()
    endif()
    set_tests_properties("${line}" PROPERTIES LABELS slow)
endwhile()
