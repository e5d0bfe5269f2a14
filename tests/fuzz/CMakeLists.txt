# libFuzzer targets, one per parser of outside input (configure with
# -DSTICTION_FUZZ=ON and clang; tools/fuzz does it, into build-fuzz/). Each
# target is tests/fuzz/<name>_fuzz.cpp with its seed corpus (and the inputs of
# past findings) in tests/fuzz/corpus/<name>/. tools/fuzz runs them for as
# long as asked, to find new failing inputs.
#
# CTest (label `fuzz`) runs each for a fixed number of inputs (RUNS, about 10 s
# here) from a fixed seed and an emptied work corpus: the same inputs on every
# machine, so a failure in CI fails the same way on a developer's box and a
# green run here means a green run there. (A run of so many seconds, as before,
# tried more inputs on a faster machine and found in CI what no run here had.)
# Two more things make it so: -reload=0 (no re-reading of the corpus folder
# every second) and setarch -R (no address randomisation: libFuzzer learns from
# the operands of comparisons, and with ASLR some of them are addresses).
# The time cap only stops a very slow machine early, on a prefix of the same
# sequence.
set(STICTION_FUZZ_MAX_SECONDS 120 CACHE STRING "Cap on the seconds of each fuzz target under CTest")

add_custom_target(fuzz)  # builds every fuzz target

# stiction_fuzz(NAME RUNS n LIBS lib...): NAME_fuzz from NAME_fuzz.cpp, and its
# CTest run of n inputs.
function(stiction_fuzz name)
  cmake_parse_arguments(F "" "RUNS" "LIBS;DEFINITIONS" ${ARGN})
  if(NOT F_RUNS)
    message(FATAL_ERROR "stiction_fuzz(${name}): RUNS is required")
  endif()
  set(exe ${name}_fuzz)
  add_executable(${exe} ${exe}.cpp)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${F_LIBS})
  target_compile_definitions(${exe} PRIVATE ${F_DEFINITIONS})
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  stiction_warnings(${exe})
  add_dependencies(fuzz ${exe})
  # New inputs go to the build tree, never into the seed corpus of the source
  # tree; the work corpus starts empty on every run (see above).
  set(work ${CMAKE_CURRENT_BINARY_DIR}/ctest/${name})
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz_test.sh ${work} $<TARGET_FILE:${exe}> -runs=${F_RUNS} -seed=1 -reload=0
                   -max_total_time=${STICTION_FUZZ_MAX_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -print_final_stats=1 -artifact_prefix=${work}/ ${dict} ${work}/corpus
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz" TIMEOUT 300)
endfunction()

stiction_fuzz(daemon_config RUNS 8000 LIBS stiction::config)
stiction_fuzz(experiment RUNS 8000 LIBS stiction::config
              DEFINITIONS STICTION_FUZZ_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/config/experiments")
stiction_fuzz(ctl_request RUNS 40000 LIBS stiction::ctl)
stiction_fuzz(can_signal RUNS 500000 LIBS stiction::hal_socketcan)
stiction_fuzz(candump RUNS 150000 LIBS stiction_analyze_readers
              DEFINITIONS STICTION_FUZZ_CAN_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config/can")
stiction_fuzz(csv RUNS 150000 LIBS stiction_analyze_readers)
stiction_fuzz(sysfs RUNS 8000 LIBS stiction::hal_analog)
stiction_fuzz(can_backend RUNS 300000 LIBS stiction::config
              DEFINITIONS STICTION_FUZZ_CAN_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config/can")
