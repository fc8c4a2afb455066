skuba_gtest(test_team_ai SOURCES test_team_ai.cpp LIBS skuba_ai_team skuba_fw_robot)
# skuba-ai end to end: usage, option errors and exit codes.
skuba_gtest(test_skuba_ai SOURCES test_skuba_ai.cpp)
target_compile_definitions(test_skuba_ai PRIVATE SKUBA_AI_EXE="$<TARGET_FILE:skuba-ai>")
add_dependencies(test_skuba_ai skuba-ai)
