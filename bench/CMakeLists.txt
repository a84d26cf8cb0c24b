# Benchmarks (issue 5).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE rolldem_render rolldem_warnings)
