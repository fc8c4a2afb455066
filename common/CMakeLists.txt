# The shared C++ core: teams, sides and frames, the field geometry, kick kinds, LCM
# channel names and constants (docs/developing.md). Every C++ component links it.
add_library(skuba_common STATIC team.cpp field_geometry.cpp progress.cpp cli.cpp)
target_include_directories(skuba_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_common PUBLIC Eigen3::Eigen)
target_compile_features(skuba_common PUBLIC cxx_std_17)
target_compile_options(skuba_common PRIVATE -Wall -Wextra -Werror)
