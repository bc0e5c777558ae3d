cmake_minimum_required(VERSION 3.16)
project(gearquad VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# CGAL headers are slow to compile on 2-core machines: cache objects where ccache exists.
find_program(GEARQUAD_CCACHE ccache)
if(GEARQUAD_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GEARQUAD_CCACHE})
endif()

option(GEARQUAD_BUILD_TESTS "Build the Catch2 tests" ON)
option(GEARQUAD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GEARQUAD_BUILD_TOOLS "Build the gearquad command-line program" ON)

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
include(cmake/sanitizers.cmake)
find_package(CGAL REQUIRED)
# 5.5 (Debian 12) or newer, CGAL 6 included: CGAL's own version file accepts only its major
# version, so the minimum is checked here.
if(CGAL_VERSION VERSION_LESS 5.5)
  message(FATAL_ERROR "gearquad needs CGAL 5.5 or newer (found ${CGAL_VERSION}); Debian 12's libcgal-dev is 5.5")
endif()
find_package(toml11 REQUIRED)

add_library(gearquad
  src/curve.cpp
  src/geometry.cpp
  src/profile_csv.cpp
  src/profile_fit.cpp
  src/section.cpp
  src/job/read.cpp
  src/job/check.cpp
  src/job/mirror.cpp
  src/decomposition.cpp
  src/seeds.cpp
  src/mesh.cpp
  src/cgal_interop.cpp
  src/version.cpp
  src/base_mesh.cpp
  src/mesh_checks.cpp
  src/refinement/refine.cpp
  src/refinement/level_fields.cpp
  src/refinement/refiner.cpp
  src/refinement/subdivision.cpp
  src/refinement/transitions.cpp
  src/refinement/assembly.cpp
  src/refinement/template_centre.cpp
  src/contact.cpp
  src/hertz.cpp
  src/pair/analysis.cpp
  src/pair/iso6336.cpp
  src/auto_areas.cpp
  src/pipeline.cpp
  src/quality.cpp
  src/smoothing.cpp src/smoothing_global.cpp
  src/argyris.cpp
  src/mesh_readers.cpp
  src/fe_model.cpp
  src/fe/calculix.cpp
  src/fe/ccx_log.cpp
  src/fe/results.cpp
  src/fe/plots.cpp
  src/cycle/plan.cpp
  src/cycle/position.cpp
  src/cycle/json.cpp
  src/cycle/run.cpp
  src/cycle/plots.cpp
  src/cycle/plan_jobs.cpp
  src/writers.cpp
  src/writers/vtu.cpp
  src/writers/msh.cpp
  src/writers/mesh_svg.cpp
  src/svg.cpp
  src/atomic_file.cpp
  src/binary_readers.cpp
)
add_library(gearquad::gearquad ALIAS gearquad)
target_include_directories(gearquad PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(gearquad PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Header-only private dependencies stay out of the installed link interface.
target_link_libraries(gearquad PUBLIC CGAL::CGAL PRIVATE $<BUILD_INTERFACE:toml11::toml11>)
target_compile_options(gearquad PRIVATE -Wall -Wextra)
set_source_files_properties(src/version.cpp PROPERTIES COMPILE_DEFINITIONS GEARQUAD_VERSION="${PROJECT_VERSION}")
set_target_properties(gearquad PROPERTIES POSITION_INDEPENDENT_CODE ON)
# A sanitized library needs the sanitizer runtimes in whatever links it, the installed consumers too.
if(GEARQUAD_SANITIZE)
  target_link_options(gearquad INTERFACE -fsanitize=address,undefined)
endif()
# zlib: compressed .vtu (--compress); without it gearquad builds and says so when asked.
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  target_compile_definitions(gearquad PRIVATE GEARQUAD_HAVE_ZLIB=1)
  target_link_libraries(gearquad PRIVATE ZLIB::ZLIB)
  set(GEARQUAD_NEEDS_ZLIB TRUE)
else()
  set(GEARQUAD_NEEDS_ZLIB FALSE)
  message(STATUS "gearquad: zlib not found, compressed .vtu output disabled")
endif()

if(GEARQUAD_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(gearquad_cli tools/gearquad.cpp tools/cmd_mesh.cpp tools/cmd_model.cpp tools/cmd_quality.cpp
                            tools/report_json.cpp tools/sweep.cpp
                            tools/cmd_cycle.cpp)
  set_target_properties(gearquad_cli PROPERTIES OUTPUT_NAME gearquad)
  target_link_libraries(gearquad_cli PRIVATE gearquad CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(gearquad_cli PRIVATE -Wall -Wextra)
  target_include_directories(gearquad_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src) # detail/side_work.h
  find_package(Threads REQUIRED)
  target_link_libraries(gearquad_cli PRIVATE Threads::Threads)
  # The C++ runtime linked in: one shared library fewer to load and relocate at every start
  # (gearquad --help 4.1-5.0 -> 3.8 ms CPU); not with the sanitizers, whose runtimes replace parts of it.
  if(NOT GEARQUAD_SANITIZE)
    target_link_options(gearquad_cli PRIVATE -static-libstdc++ -static-libgcc)
  endif()
  add_executable(gearquad_example examples/mesh_and_use_cgal.cpp)
  target_link_libraries(gearquad_example PRIVATE gearquad)
  add_executable(gearquad_example_own_tooth examples/own_tooth_and_area.cpp)
  target_link_libraries(gearquad_example_own_tooth PRIVATE gearquad)
  install(TARGETS gearquad_cli RUNTIME DESTINATION bin)
endif()

if(GEARQUAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

if(GEARQUAD_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# Installation: library, headers and a CMake package so that users can find_package(gearquad).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS gearquad EXPORT gearquadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/gearquad DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gearquadTargets NAMESPACE gearquad:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gearquad)
configure_package_config_file(cmake/gearquadConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gearquadConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gearquad)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gearquadConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gearquadConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/gearquadConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gearquad)
