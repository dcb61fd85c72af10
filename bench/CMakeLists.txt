# Benchmarks (Google Benchmark); results and the commands that made them: docs/PERFORMANCE.md.
find_package(benchmark REQUIRED)
add_executable(bench_contact_time contact_time_bench.cpp)
target_link_libraries(bench_contact_time PRIVATE shallowbox::core benchmark::benchmark shallowbox_warnings)
add_executable(bench_maps maps_bench.cpp)
target_link_libraries(bench_maps PRIVATE shallowbox::maps benchmark::benchmark shallowbox_warnings)
target_compile_definitions(bench_maps PRIVATE SHALLOWBOX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_executable(bench_edmd_gas edmd_gas_bench.cpp)
target_link_libraries(bench_edmd_gas PRIVATE shallowbox::edmd benchmark::benchmark shallowbox_warnings)
