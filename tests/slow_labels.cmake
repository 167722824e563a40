# Included by ctest after the doctest tests it discovered (CMakeLists.txt). Every discovered test
# case gets the CTest label `doctest` (tools/test runs them in a few processes under the
# sanitizers, and the other entries, `ctest -LE doctest`, through CTest), and the test cases of the
# doctest suite "slow" get `doctest;slow`; each from one listing. (doctest's ADD_LABELS starts the
# test binary once per test case at build time instead: 368 starts, about 1 s each under the
# sanitizers.) The names are cut at newlines by hand, not as a CMake list, so a name may hold ';'
# or brackets.
if(NOT EXISTS "${DODGE_TESTS_EXE}")
    return() # not built yet: doctest's include file reports that
endif()

# dodge_label_listed(LABELS ARGS...): LABELS on every test case `dodge_tests ARGS...` lists.
function(dodge_label_listed labels)
    execute_process(COMMAND "${DODGE_TESTS_EXE}" --list-test-cases ${ARGN}
                    OUTPUT_VARIABLE out
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "listing the test cases of ${DODGE_TESTS_EXE} ${ARGN} failed (${rc}): ${out}")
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
        set_tests_properties("${line}" PROPERTIES LABELS "${labels}")
    endwhile()
endfunction()

dodge_label_listed(doctest)
dodge_label_listed("doctest;slow" --test-suite=slow)
