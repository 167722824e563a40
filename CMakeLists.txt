cmake_minimum_required(VERSION 3.25)
project(dodgeball VERSION 0.1.0 LANGUAGES CXX)

# Dodgeball: a tick-based terminal dodgeball game whose NPC learns movement from play.
# One static library per module (see docs/ARCHITECTURE.md); sources are globbed per folder so
# adding a file needs no edit here.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(DODGE_WERROR "Treat warnings as errors" OFF)
option(DODGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DODGE_BENCH "Build the Google Benchmark programs in bench/" ON)
option(DODGE_FUZZ "Build libFuzzer targets (needs clang)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(doctest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
set(CURSES_NEED_WIDE TRUE)
set(CURSES_NEED_NCURSES TRUE)
find_package(Curses REQUIRED)
# LBFGSpp (Debian liblbfgspp-dev, header-only on Eigen): the bounded L-BFGS of the IRL fit.
find_path(LBFGSPP_INCLUDE_DIR LBFGSB.h REQUIRED)

add_library(dodge_warnings INTERFACE)
target_compile_options(dodge_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion)
if(DODGE_WERROR)
    target_compile_options(dodge_warnings INTERFACE -Werror)
endif()
if(DODGE_SANITIZE)
    target_compile_options(dodge_warnings INTERFACE -fsanitize=address,undefined
                                                    -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_link_options(dodge_warnings INTERFACE -fsanitize=address,undefined)
endif()

configure_file(include/dodge/version.hpp.in ${CMAKE_BINARY_DIR}/generated/dodge/version.hpp @ONLY)

# dodge_module(NAME DEPS...) builds src/NAME/*.cpp into the static library dodge_NAME.
function(dodge_module name)
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
    if(NOT srcs)
        set(srcs ${CMAKE_BINARY_DIR}/generated/empty_${name}.cpp)
        file(WRITE ${srcs} "// module ${name} has no sources yet\n")
    endif()
    add_library(dodge_${name} STATIC ${srcs})
    target_include_directories(dodge_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                                    ${CMAKE_BINARY_DIR}/generated
                                             PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(dodge_${name} PUBLIC ${ARGN} PRIVATE dodge_warnings)
endfunction()

dodge_module(core)
dodge_module(control dodge_core fmt::fmt nlohmann_json::nlohmann_json)
dodge_module(learning Eigen3::Eigen)
target_include_directories(dodge_learning SYSTEM PRIVATE ${LBFGSPP_INCLUDE_DIR})
dodge_module(agent dodge_core dodge_control dodge_learning)
dodge_module(persist dodge_core dodge_learning dodge_agent ZLIB::ZLIB)
dodge_module(ui dodge_core dodge_agent ${CURSES_LIBRARIES})
target_include_directories(dodge_ui PRIVATE ${CURSES_INCLUDE_DIRS})
dodge_module(app dodge_core dodge_control dodge_learning dodge_agent dodge_persist dodge_ui
             fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)

add_executable(dodgeball src/main.cpp)
target_link_libraries(dodgeball PRIVATE dodge_app dodge_warnings)
# The game finds saves/ next to its sources when run from the build tree.
target_compile_definitions(dodge_app PRIVATE DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The example bots of the external player protocol (docs/PROTOCOL.md, examples/).
add_executable(example_bot examples/bot.cpp)
target_link_libraries(example_bot PRIVATE nlohmann_json::nlohmann_json dodge_warnings)

enable_testing()
include(doctest)
file(GLOB_RECURSE test_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
add_executable(dodge_tests tests/main.cpp ${test_srcs})
target_include_directories(dodge_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(dodge_tests PRIVATE dodge_app doctest::doctest dodge_warnings)
target_compile_definitions(dodge_tests PRIVATE DODGE_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
                                               DODGE_BINARY="$<TARGET_FILE:dodgeball>"
                                               DODGE_EXAMPLE_BOT="$<TARGET_FILE:example_bot>"
                                               DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(dodge_tests dodgeball example_bot)
# The headers most test files parse, precompiled once (CI builds twice without ccache: issue 14).
# tests/main.cpp defines DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN before doctest.h, so it parses its own.
option(DODGE_PCH "Precompile the heavy headers of the test program" ON)
if(DODGE_PCH)
    target_precompile_headers(dodge_tests PRIVATE <doctest/doctest.h> <Eigen/Core> <string> <vector>
                              <algorithm> <sstream> <filesystem> <fstream> <optional>)
    set_source_files_properties(tests/main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()
# The doctest suite "slow" (`* doctest::test_suite("slow")`) marks the heavy statistical tests,
# which tools/test runs in the Release build and skips under the sanitizers (-LE slow): its
# test cases get the CTest label slow, and every discovered case the label doctest, from
# tests/slow_labels.cmake, which ctest runs after the discovered tests (two listings; ADD_LABELS
# would start the binary once per test case at build time, minutes under the sanitizers). Under
# the sanitizers tools/test runs the doctest cases in a few processes and the rest through ctest.
doctest_discover_tests(dodge_tests)
# doctest's discovery hands the test names to CMake as a list: a ';' splits a name (each fragment
# matches no test case and "passes", so it never runs under ctest) and an unbalanced '[' or ']'
# swallows the names after it. tests/check_test_names.sh refuses such names.
add_test(NAME test_names_have_no_semicolon
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/check_test_names.sh $<TARGET_FILE:dodge_tests>)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/dodge_tests_slow.cmake
     CONTENT "set(DODGE_TESTS_EXE [==[$<TARGET_FILE:dodge_tests>]==])
include([==[${PROJECT_SOURCE_DIR}/tests/slow_labels.cmake]==])
")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_BINARY_DIR}/dodge_tests_slow.cmake)

# End-to-end tests of the real binary in a real terminal (tmux); see tests/e2e/.
file(GLOB e2e_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/e2e/*.sh)
foreach(t ${e2e_tests})
    get_filename_component(tname ${t} NAME_WE)
    add_test(NAME e2e.${tname} COMMAND bash ${t} $<TARGET_FILE:dodgeball>)
    set_tests_properties(e2e.${tname} PROPERTIES TIMEOUT 120 LABELS e2e)
endforeach()

# Golden outputs (issue 14): headless JSON, recordings and their replay, `save info` and
# `mdp export` of ten flag sets, hashed against tests/data/golden/outputs.sha256.
add_test(NAME golden.outputs
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/golden/outputs.sh $<TARGET_FILE:dodgeball>)
# Labelled slow too: the byte comparison needs no sanitizer, so only the Release run pays its ~20 s.
set_tests_properties(golden.outputs PROPERTIES TIMEOUT 600 LABELS "golden;slow")

# Bounded inputs (issue 13): the bad-input corpus and the reduced save torture, against the real
# binary, each case under 15 s; the corpus checks peak RSS <= 1 GiB except under the sanitizers
# (their shadow memory counts; there allocator_may_return_null=1 turns a huge allocation into
# bad_alloc, which the top-level guard reports).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
    set(bad_flags "")
    set(torture_flags "")
    if(DODGE_SANITIZE)
        set(bad_flags "--no-rss")
        set(torture_flags "--sanitizer")
    endif()
    add_test(NAME bad_inputs.corpus
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/bad_inputs/corpus.py
                     $<TARGET_FILE:dodgeball> ${bad_flags})
    add_test(NAME bad_inputs.save_torture
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/bad_inputs/save_torture.py
                     $<TARGET_FILE:dodgeball> ${torture_flags})
    set_tests_properties(bad_inputs.corpus bad_inputs.save_torture PROPERTIES
                         TIMEOUT 180 LABELS bad_inputs
                         ENVIRONMENT "ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=0")
endif()

# libFuzzer targets (clang only): fuzz/CMakeLists.txt.
if(DODGE_FUZZ)
    add_subdirectory(fuzz)
endif()

if(DODGE_BENCH)
    find_package(benchmark REQUIRED)
    file(GLOB bench_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
    if(bench_srcs)
        add_executable(dodge_bench ${bench_srcs})
        target_include_directories(dodge_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
        target_link_libraries(dodge_bench PRIVATE dodge_app benchmark::benchmark dodge_warnings)
        target_compile_definitions(dodge_bench PRIVATE
                                   DODGE_EXAMPLE_BOT="$<TARGET_FILE:example_bot>"
                                   DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
        add_dependencies(dodge_bench example_bot)
    endif()
endif()
