add_subdirectory(vision)
add_subdirectory(control)
add_subdirectory(strategy)
