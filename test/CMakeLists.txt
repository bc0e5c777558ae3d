find_package(Catch2 2 REQUIRED)
include(Catch)
add_library(gearquad_test_main STATIC test_main.cpp)
target_link_libraries(gearquad_test_main PUBLIC Catch2::Catch2)

set(GEARQUAD_TESTS test_curve test_geometry test_profile test_job test_decomposition test_seeds
    test_base_mesh test_refinement test_quality test_smoothing test_argyris test_fe_model test_hertz_discs test_hertz test_pair_analysis test_writers test_pipeline)
foreach(t ${GEARQUAD_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE gearquad gearquad_test_main)
  target_compile_definitions(${t} PRIVATE GEARQUAD_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                          GEARQUAD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${t} TEST_SPEC "~[sweep]")
endforeach()

if(GEARQUAD_BUILD_TOOLS)
  # End-to-end: the CLI on the example jobs and on bad inputs, and the outputs read back by
  # the real readers where installed (gmsh, VTK via python3).
  add_test(NAME cli_end_to_end
           COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh
                   $<TARGET_FILE:gearquad_cli> ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  add_test(NAME example_program COMMAND gearquad_example ${CMAKE_CURRENT_BINARY_DIR}/example.off)
endif()

# The installed package works for a consumer project: install to a scratch prefix, then
# configure and build a tiny project that calls find_package(gearquad).
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900)
