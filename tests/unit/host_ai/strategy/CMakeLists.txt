skuba_gtest(test_strategy SOURCES test_game_state.cpp test_strategy.cpp test_skills.cpp LIBS skuba_ai_strategy)
