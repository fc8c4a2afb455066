# bench/sim: the plant's speed (docs/simulator.md, "Benchmark").
add_executable(bench_sim bench_world.cpp)
target_link_libraries(bench_sim PRIVATE skuba_sim benchmark::benchmark)
target_compile_options(bench_sim PRIVATE -Wall -Wextra -Werror)
