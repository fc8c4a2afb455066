# skuba-radio-bridge: radio frames between LCM and a base station on a serial port
# (COBS + CRC-16 framing, docs/ssl_interop.md).
add_library(skuba_radio_bridge STATIC link_codec.cpp serial_port.cpp bridge.cpp)
target_include_directories(skuba_radio_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(skuba_radio_bridge PUBLIC skuba_gc skuba_fw_common skuba_common skuba_bus skuba_lcm_cpp)
target_compile_options(skuba_radio_bridge PRIVATE -Wall -Wextra -Werror)

add_executable(skuba-radio-bridge skuba_radio_bridge_main.cpp)
target_link_libraries(skuba-radio-bridge PRIVATE skuba_radio_bridge)
target_compile_options(skuba-radio-bridge PRIVATE -Wall -Wextra -Werror)
set_target_properties(skuba-radio-bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(tests)
