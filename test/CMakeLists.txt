find_package(Catch2 2 REQUIRED)
include(Catch)
add_library(gearquad_test_main STATIC test_main.cpp)
target_link_libraries(gearquad_test_main PUBLIC Catch2::Catch2)

set(GEARQUAD_TESTS test_curve test_geometry test_profile test_job test_decomposition test_seeds
    test_base_mesh test_refinement test_level_fields test_quality test_smoothing test_argyris test_fe_model
    test_calculix test_hertz_discs test_hertz test_pair_analysis test_pair_model test_writers test_pipeline
    test_mesh_readers test_output_files)
# The mesh cycle (issue 12).
list(APPEND GEARQUAD_TESTS test_cycle)
# Work on second threads gives what one thread gives (issue 14).
list(APPEND GEARQUAD_TESTS test_threads)
# The automatic contact refinement's size rule (issue 10).
list(APPEND GEARQUAD_TESTS test_pipeline_contact)
# Asymmetric teeth under either sense of rotation: the mirrored job (issue 12).
list(APPEND GEARQUAD_TESTS test_sense)
foreach(t ${GEARQUAD_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE gearquad gearquad_test_main)
  target_compile_definitions(${t} PRIVATE GEARQUAD_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                          GEARQUAD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # --warn NoTests: a ctest name that matches no Catch2 test fails instead of passing with
  # "No tests ran". SKIP_RETURN_CODE 77: test_main.cpp's code for a [ccx] test without ccx.
  catch_discover_tests(${t} TEST_SPEC "~[sweep]" EXTRA_ARGS --warn NoTests PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Every ctest name built from a Catch2 test runs exactly that test, and every Catch2 test has
# one ctest name (a name with ';' was split by CMake into names that ran nothing and passed).
set(GEARQUAD_TEST_BINARIES)
foreach(t ${GEARQUAD_TESTS})
  list(APPEND GEARQUAD_TEST_BINARIES $<TARGET_FILE:${t}>)
endforeach()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME test_names_run_one_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.py ${CMAKE_CTEST_COMMAND}
                   ${PROJECT_BINARY_DIR} ${GEARQUAD_TEST_BINARIES})
endif()

if(GEARQUAD_BUILD_TOOLS)
  # End-to-end: the CLI on the example jobs and on bad inputs, and the outputs read back by
  # the real readers where installed (gmsh, VTK via python3).
  add_test(NAME cli_end_to_end
           COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh
                   $<TARGET_FILE:gearquad_cli> ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  add_test(NAME example_program COMMAND gearquad_example ${CMAKE_CURRENT_BINARY_DIR}/example.off)
  add_test(NAME example_own_tooth_and_area COMMAND gearquad_example_own_tooth)
endif()

# gearquad model --driving-flanks / [pair] driving_flanks: the reversed deck is the hand-swapped
# job's, report.json states the sense (issue 12).
if(GEARQUAD_BUILD_TOOLS AND Python3_Interpreter_FOUND)
  add_test(NAME cli_sense
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sense.sh $<TARGET_FILE:gearquad_cli> ${PROJECT_SOURCE_DIR}/data
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_sense_out)
endif()

# The installed package works for a consumer project: install to a scratch prefix, then
# configure and build a tiny project that calls find_package(gearquad).
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900)

# A small fixed-seed sample of the mutation fuzzer (scripts/fuzz_inputs.py; the long runs are
# the script's): no crash, sanitizer report, hang, std::bad_alloc, non-finite number written, odd exit
# or machine-text message on 150 mutated inputs.
if(GEARQUAD_BUILD_TOOLS AND Python3_Interpreter_FOUND)
  set(_fuzz_args --cases 150 --seed 1 --timeout 30 --fail-on crash,sanitizer,hang,bad_alloc,garbage,other_exit,unclear_error)
  if(GEARQUAD_SANITIZE)
    list(APPEND _fuzz_args --sanitizer --timeout 120)
  endif()
  add_test(NAME fuzz_sample
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/fuzz_inputs.py --gearquad $<TARGET_FILE:gearquad_cli>
                   --data ${PROJECT_SOURCE_DIR}/data --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz_sample ${_fuzz_args})
  set_tests_properties(fuzz_sample PROPERTIES TIMEOUT 600)
endif()

# The random-design robustness sweep (scripts/robustness_sweep.py, issue 15; the long run is the
# script's): a fixed-seed sample of 300 designs through `gearquad mesh` (refined, smoothed) and a
# share through `gearquad model`, every outcome valid or a confirmed error of a named kind
# (test/robustness/known/ keeps open reproducers outside ctest).
# robustness_regressions replays every reproducer in test/robustness/ and checks its outcome.
if(GEARQUAD_BUILD_TOOLS AND Python3_Interpreter_FOUND)
  # Under the sanitizers the per-run address-space limit would keep ASan from reserving its
  # shadow memory (every run "crashes" at start-up), and runs are several times slower.
  set(_sweep_args --timeout 60)
  set(_sweep_ctest_timeout 600)
  if(GEARQUAD_SANITIZE)
    set(_sweep_args --timeout 600 --mem-gb 40000)
    set(_sweep_ctest_timeout 5400)
  endif()
  add_test(NAME robustness_sample
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/robustness_sweep.py --gearquad $<TARGET_FILE:gearquad_cli>
                   --designs 300 --seed 1 --jobs 2 --check ${_sweep_args}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/robustness_sample)
  set_tests_properties(robustness_sample PROPERTIES TIMEOUT ${_sweep_ctest_timeout})
  add_test(NAME robustness_regressions
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/robustness_sweep.py --gearquad $<TARGET_FILE:gearquad_cli>
                   --replay ${CMAKE_CURRENT_SOURCE_DIR}/robustness ${_sweep_args}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/robustness_regressions)
  set_tests_properties(robustness_regressions PROPERTIES TIMEOUT ${_sweep_ctest_timeout})
endif()
