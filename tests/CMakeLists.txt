add_subdirectory(unit)
add_subdirectory(pil)
add_subdirectory(hil)
add_subdirectory(fuzz)
