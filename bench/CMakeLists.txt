# Benchmarks (issue 5).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE rolldem_render rolldem_warnings)
add_executable(bench_push bench_push.cpp)
target_link_libraries(bench_push PRIVATE rolldem_app CLI11::CLI11 rolldem_warnings)
add_executable(export_liggghts liggghts/export_liggghts.cpp)
target_link_libraries(export_liggghts PRIVATE rolldem_app CLI11::CLI11 rolldem_warnings)
