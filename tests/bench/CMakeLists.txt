# Benchmarks: built on demand (make bench), never part of make test.
find_package(benchmark CONFIG REQUIRED)
add_executable(cw_bench_ecs EXCLUDE_FROM_ALL ecs_bench.cpp)
target_link_libraries(cw_bench_ecs PRIVATE cw_engine benchmark::benchmark)
