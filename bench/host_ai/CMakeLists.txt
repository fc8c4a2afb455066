# bench/host_ai: Google Benchmark programs for the host AI (figures in docs/).
add_executable(bench_ai_control bench_control.cpp)
target_link_libraries(bench_ai_control PRIVATE skuba_ai_control benchmark::benchmark)
target_compile_options(bench_ai_control PRIVATE -Wall -Wextra -Werror)
