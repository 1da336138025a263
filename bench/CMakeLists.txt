# Google Benchmark programs (outside the test suite): build with -DAEROBPM_BENCHMARKS=ON (default).
find_package(benchmark REQUIRED)
add_executable(bench_kernel bench_kernel.cpp)
target_link_libraries(bench_kernel PRIVATE aerobpm_experiments aerobpm_source_tree benchmark::benchmark)
add_executable(bench_effects bench_effects.cpp)
target_link_libraries(bench_effects PRIVATE aerobpm_experiments aerobpm_source_tree benchmark::benchmark)
add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE aerobpm_experiments aerobpm_source_tree benchmark::benchmark)
