# libFuzzer targets (clang only), built when the top level is configured with -DDODGE_FUZZ=ON.
# The project's libraries must be instrumented too, so configure the whole build folder with
#   CXX=clang++ cmake -S . -B build-fuzz -DDODGE_FUZZ=ON -DDODGE_BENCH=OFF \
#       -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#       -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all"
# (fuzz/run.sh SECONDS does exactly that, then runs each target on a copy of its corpus).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DODGE_FUZZ=ON needs clang: configure with CXX=clang++")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    message(WARNING "DODGE_FUZZ: CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link,address,undefined; "
                    "the libraries will not be instrumented (see fuzz/CMakeLists.txt)")
endif()

set(DODGE_FUZZ_TARGETS fuzz_save_loader fuzz_script_parser fuzz_mdp_parser)
foreach(target ${DODGE_FUZZ_TARGETS})
    add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
    target_link_libraries(${target} PRIVATE dodge_persist dodge_agent dodge_control dodge_learning
                                            dodge_core dodge_warnings)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined
                                             -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
add_custom_target(fuzz_all DEPENDS ${DODGE_FUZZ_TARGETS})
