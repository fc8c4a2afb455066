# StrategyModule: game state, roles and per-robot tasks.
add_library(skuba_ai_strategy STATIC game_state.cpp strategy.cpp)
target_include_directories(skuba_ai_strategy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_ai_strategy PUBLIC Eigen3::Eigen skuba_ai_control skuba_ai_vision)
target_compile_options(skuba_ai_strategy PRIVATE -Wall -Wextra -Werror)
