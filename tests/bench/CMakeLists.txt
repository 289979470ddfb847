# Benchmarks of engine/: built on demand (make bench), never part of make test.
cw_bench(cw_bench_ecs ecs_bench.cpp)
cw_bench(cw_bench_render render_bench.cpp)
target_link_libraries(cw_bench_render PRIVATE cw_render cw_content PkgConfig::EPOXY)
# Culling CPU cost at 5,000 objects (the culler's cull_ms target); `make bench BENCH=culling`.
cw_bench(cw_bench_culling culling_bench.cpp)
target_link_libraries(cw_bench_culling PRIVATE cw_visibility cw_assets PkgConfig::EPOXY)
