# dem_bench: Google Benchmark timings of the particle engine on the full-resolution plate
# (one step, and the stable-step bound). Run: build/apps/bench/dem_bench --benchmark_min_time=2
find_package(benchmark REQUIRED)

add_executable(dem_bench dem_bench.cc)
target_link_libraries(dem_bench PRIVATE fdem_dem benchmark::benchmark)
target_compile_options(dem_bench PRIVATE ${FDEM_WARNINGS})

# fem_bench: the continuum model's static solve (up to about 10^6 unknowns) and explicit step.
# Run: build/apps/bench/fem_bench
add_executable(fem_bench fem_bench.cc)
target_link_libraries(fem_bench PRIVATE fdem_fem benchmark::benchmark)
target_compile_options(fem_bench PRIVATE ${FDEM_WARNINGS})
fdem_use_deal_ii(fem_bench)
