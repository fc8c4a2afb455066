# bench/vision: VisionModule cost per 2-camera 6v6 frame (figures in docs/host_ai_vision.md).
add_executable(bench_ai_vision bench_vision.cpp)
target_link_libraries(bench_ai_vision PRIVATE skuba_ai_vision benchmark::benchmark)
target_compile_options(bench_ai_vision PRIVATE -Wall -Wextra -Werror)
