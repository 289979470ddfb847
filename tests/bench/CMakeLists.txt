# Benchmarks of engine/: built on demand (make bench), never part of make test.
cw_bench(cw_bench_ecs ecs_bench.cpp)
