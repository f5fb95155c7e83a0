# dem_bench: Google Benchmark timings of the particle engine on the full-resolution plate
# (one step, and the stable-step bound). Run: build/apps/bench/dem_bench --benchmark_min_time=2
find_package(benchmark REQUIRED)

add_executable(dem_bench dem_bench.cc)
target_link_libraries(dem_bench PRIVATE fdem_dem benchmark::benchmark)
target_compile_options(dem_bench PRIVATE ${FDEM_WARNINGS})
