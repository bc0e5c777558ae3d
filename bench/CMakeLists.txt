add_executable(gearquad_bench bench_base_mesh.cpp bench_refinement.cpp bench_smoothing.cpp bench_analysis.cpp)
target_link_libraries(gearquad_bench PRIVATE gearquad benchmark::benchmark)
target_compile_definitions(gearquad_bench PRIVATE GEARQUAD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
