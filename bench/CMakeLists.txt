find_package(benchmark REQUIRED)
add_executable(sedsph_micro_bench micro_bench.cpp)
target_link_libraries(sedsph_micro_bench PRIVATE sedsph_lib benchmark::benchmark)
target_compile_definitions(sedsph_micro_bench PRIVATE SEDSPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
