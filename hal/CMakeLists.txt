# The HAL contract (include/skuba/hal.h) and its two sides.
add_library(skuba_hal_contract INTERFACE)
target_include_directories(skuba_hal_contract INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# Target side: the FPGA register map. Built natively too, so its behaviour can be tested
# against a register file in RAM.
add_library(skuba_hal_target STATIC target/hal_target.c)
target_include_directories(skuba_hal_target PUBLIC target)
target_link_libraries(skuba_hal_target PUBLIC skuba_hal_contract PRIVATE skuba_fw_flags)

if(NOT SKUBA_SOFTCORE)
  add_library(skuba_hal_sim STATIC sim/hal_sim.c)
  target_include_directories(skuba_hal_sim PUBLIC sim)
  target_link_libraries(skuba_hal_sim PUBLIC skuba_hal_contract skuba_fw_common PRIVATE skuba_fw_flags)
endif()

# The kicker board's HAL contract (include/skuba/kicker_hal.h) and its two sides.
add_library(skuba_kicker_hal_target STATIC target/kicker_hal_target.c)
target_include_directories(skuba_kicker_hal_target PUBLIC target)
target_link_libraries(skuba_kicker_hal_target PUBLIC skuba_hal_contract PRIVATE skuba_fw_flags)

if(NOT SKUBA_SOFTCORE)
  add_library(skuba_kicker_hal_sim STATIC sim/kicker_hal_sim.c)
  target_include_directories(skuba_kicker_hal_sim PUBLIC sim)
  target_link_libraries(skuba_kicker_hal_sim PUBLIC skuba_hal_contract skuba_hal_sim skuba_fw_common PRIVATE skuba_fw_flags)
endif()
