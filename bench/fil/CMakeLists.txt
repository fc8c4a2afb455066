add_executable(bench_fil bench_fil.cpp)
target_link_libraries(bench_fil PRIVATE skuba_sim_fil skuba_ai_radio)
target_compile_options(bench_fil PRIVATE -Wall -Wextra -Werror)
